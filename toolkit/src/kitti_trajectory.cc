#include "cairn/toolkit/kitti_trajectory.h"

#include <Eigen/Core>

#include "cairn/core/atomic_file.h"
#include "cairn/core/text_fields.h"

namespace cairn {

Status WriteKitti(const std::string& path, const Trajectory& trajectory, AtomicFileSet* outputs) {
  // KITTI has no timestamps: the poses only have to be there and finite.
  if (trajectory.poses.empty()) return Status::InvalidArgument(path + ": trajectory has no poses");
  for (size_t i = 0; i < trajectory.poses.size(); ++i) {
    const SE3& pose = trajectory.poses[i].pose;
    if (!pose.t.allFinite() || !pose.q.coeffs().allFinite() || pose.q.norm() == 0.0) {
      return Status::InvalidArgument(path + ": trajectory pose " + std::to_string(i) +
                                     " is not finite");
    }
  }
  std::string content;
  for (const StampedPose& stamped : trajectory.poses) {
    const Eigen::Matrix3d rotation = stamped.pose.q.normalized().toRotationMatrix();
    for (int row = 0; row < 3; ++row) {
      for (int col = 0; col < 3; ++col) content += FormatDouble(rotation(row, col)) + ' ';
      content += FormatDouble(stamped.pose.t[row]) + (row < 2 ? ' ' : '\n');
    }
  }
  return WriteOrStage(outputs, path, content);
}

}  // namespace cairn
