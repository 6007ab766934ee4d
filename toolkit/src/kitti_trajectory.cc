#include "cairn/toolkit/kitti_trajectory.h"

#include <Eigen/Core>

#include "cairn/core/atomic_file.h"
#include "cairn/core/text_fields.h"

namespace cairn {

Status WriteKitti(const std::string& path, const Trajectory& trajectory) {
  CAIRN_RETURN_IF_ERROR(CheckTrajectory(trajectory).WithPrefix(path));
  std::string content;
  for (const StampedPose& stamped : trajectory.poses) {
    const Eigen::Matrix3d rotation = stamped.pose.q.normalized().toRotationMatrix();
    for (int row = 0; row < 3; ++row) {
      for (int col = 0; col < 3; ++col) content += FormatDouble(rotation(row, col)) + ' ';
      content += FormatDouble(stamped.pose.t[row]) + (row < 2 ? ' ' : '\n');
    }
  }
  return WriteFileAtomically(path, content);
}

}  // namespace cairn
