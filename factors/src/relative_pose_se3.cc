#include "cairn/factors/relative_pose_se3.h"

#include "cairn/core/information.h"
#include "cairn/core/vertex.h"
#include "cairn/factors/relative_pose_se3_analytic.h"
#include "factor_type_util.h"

namespace cairn {

std::unique_ptr<ceres::CostFunction> MakeRelativePoseSE3Cost(
    const SE3& measurement, const Eigen::Matrix<double, 6, 6>& information) {
  const Eigen::Matrix<double, 6, 6> sqrt_information = SquareRootInformation<6>(information);
  // Analytic Jacobians: ~11x less CPU per edge than the autodiff functor (RelativePoseSE3Error,
  // kept as the reference the tests compare against); see docs/benchmarks.md.
  return std::make_unique<RelativePoseSE3AnalyticCost>(measurement.t, measurement.q.normalized(),
                                                       sqrt_information);
}

FactorType RelativePoseSE3Type() {
  FactorType type =
      internal::RelativePoseShape<SE3>("relative_pose_se3", kRelativePoseSE3Tag, VertexKind::kSE3);
  type.normalize_measurement = internal::NormalizeSE3PoseMeasurement;
  type.make_cost = [](const Factor& factor) {
    return MakeRelativePoseSE3Cost(SE3::FromArray(factor.measurement.data()), factor.information);
  };
  return type;
}

}  // namespace cairn
