#ifndef CAIRN_TOOLKIT_KITTI_TRAJECTORY_H_
#define CAIRN_TOOLKIT_KITTI_TRAJECTORY_H_

#include <string>

#include "cairn/core/status.h"
#include "cairn/toolkit/trajectory.h"

namespace cairn {

// Writes `trajectory` in the KITTI odometry format: one pose a line, in the trajectory's order,
// the first three rows of its 4x4 body-to-world matrix [R t] row-major (12 numbers, shortest
// exactly-round-tripping); no timestamps, no comment (KITTI files have none). SE2 poses are
// already lifted (trajectory.h). Atomic as WriteTum; fails without writing on an empty
// trajectory or a pose that is not finite (timestamps are not looked at: KITTI has none).
// With `outputs`, staged there instead (published by its Commit, cairn/core/atomic_file.h).
Status WriteKitti(const std::string& path, const Trajectory& trajectory,
                  AtomicFileSet* outputs = nullptr);

}  // namespace cairn

#endif  // CAIRN_TOOLKIT_KITTI_TRAJECTORY_H_
