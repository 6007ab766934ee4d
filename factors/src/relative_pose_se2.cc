#include "cairn/factors/relative_pose_se2.h"

#include <Eigen/Cholesky>
#include <ceres/autodiff_cost_function.h>

#include "cairn/factors/relative_pose_se2_error.h"

namespace cairn {

std::unique_ptr<ceres::CostFunction> MakeRelativePoseSE2Cost(const SE2& measurement,
                                                             const Eigen::Matrix3d& information) {
  const Eigen::Matrix3d sqrt_information = information.llt().matrixU();
  const Eigen::Vector3d z(measurement.t.x(), measurement.t.y(), measurement.theta);
  return std::make_unique<ceres::AutoDiffCostFunction<RelativePoseSE2Error, 3, 3, 3>>(
      new RelativePoseSE2Error(z, sqrt_information));
}

}  // namespace cairn
