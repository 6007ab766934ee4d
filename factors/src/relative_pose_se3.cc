#include "cairn/factors/relative_pose_se3.h"

#include <Eigen/Cholesky>
#include <ceres/autodiff_cost_function.h>

#include "cairn/factors/relative_pose_se3_error.h"

namespace cairn {

std::unique_ptr<ceres::CostFunction> MakeRelativePoseSE3Cost(
    const SE3& measurement, const Eigen::Matrix<double, 6, 6>& information) {
  const Eigen::Matrix<double, 6, 6> sqrt_information = information.llt().matrixU();
  return std::make_unique<ceres::AutoDiffCostFunction<RelativePoseSE3Error, 6, 7, 7>>(
      new RelativePoseSE3Error(measurement.t, measurement.q.normalized(), sqrt_information));
}

}  // namespace cairn
