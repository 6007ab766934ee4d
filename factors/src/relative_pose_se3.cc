#include "cairn/factors/relative_pose_se3.h"

#include "cairn/core/information.h"
#include "cairn/factors/relative_pose_se3_analytic.h"

namespace cairn {

std::unique_ptr<ceres::CostFunction> MakeRelativePoseSE3Cost(
    const SE3& measurement, const Eigen::Matrix<double, 6, 6>& information) {
  const Eigen::Matrix<double, 6, 6> sqrt_information = SquareRootInformation<6>(information);
  // Analytic Jacobians: ~11x less CPU per edge than the autodiff functor (RelativePoseSE3Error,
  // kept as the reference the tests compare against); see docs/benchmarks.md.
  return std::make_unique<RelativePoseSE3AnalyticCost>(measurement.t, measurement.q.normalized(),
                                                       sqrt_information);
}

}  // namespace cairn
