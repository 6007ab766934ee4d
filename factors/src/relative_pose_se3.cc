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
  FactorType type = internal::FactorShape("relative_pose_se3", kRelativePoseSE3Tag,
                                          {kVertexSE3Tag, kVertexSE3Tag}, 7, 6);
  type.relative_pose = true;
  type.normalize_measurement = internal::NormalizeSE3PoseMeasurement;
  type.make_cost = [](const Factor& factor) {
    return MakeRelativePoseSE3Cost(SE3::FromArray(factor.measurement.data()), factor.information);
  };
  type.predict_forward = [](const Factor& factor, const double* from, double* to) {
    (SE3::FromArray(from) * SE3::FromArray(factor.measurement.data())).ToArray(to);
  };
  type.predict_backward = [](const Factor& factor, const double* to, double* from) {
    (SE3::FromArray(to) * SE3::FromArray(factor.measurement.data()).Inverse()).ToArray(from);
  };
  return type;
}

}  // namespace cairn
