#include "cairn/factors/builtin_factors.h"

#include <cmath>

#include <Eigen/Cholesky>

#include "cairn/core/pose.h"
#include "cairn/factors/relative_pose_se2.h"
#include "cairn/factors/relative_pose_se3.h"

namespace cairn {
namespace {

FactorType RelativePoseSE2Type() {
  FactorType type;
  type.name = "relative_pose_se2";
  type.tag = kRelativePoseSE2Tag;
  type.vertex_kinds = {VertexKind::kSE2, VertexKind::kSE2};
  type.measurement_size = 3;
  type.error_size = 3;
  type.make_cost = [](const Factor& factor) {
    return MakeRelativePoseSE2Cost(SE2::FromArray(factor.measurement.data()),
                                   factor.information);
  };
  type.predict_forward = [](const Factor& factor, const double* from, double* to) {
    (SE2::FromArray(from) * SE2::FromArray(factor.measurement.data())).ToArray(to);
  };
  type.predict_backward = [](const Factor& factor, const double* to, double* from) {
    (SE2::FromArray(to) * SE2::FromArray(factor.measurement.data()).Inverse()).ToArray(from);
  };
  return type;
}

Status NormalizeQuaternionMeasurement(std::vector<double>* measurement) {
  double* q = measurement->data() + 3;
  const double norm = Eigen::Map<const Eigen::Vector4d>(q).stableNorm();  // no overflow
  if (!(norm > 1e-12) || !std::isfinite(norm)) {
    return Status::InvalidArgument("measurement quaternion is zero or not normalizable");
  }
  for (int i = 0; i < 4; ++i) q[i] /= norm;
  return Status::Ok();
}

FactorType RelativePoseSE3Type() {
  FactorType type;
  type.name = "relative_pose_se3";
  type.tag = kRelativePoseSE3Tag;
  type.vertex_kinds = {VertexKind::kSE3, VertexKind::kSE3};
  type.measurement_size = 7;
  type.error_size = 6;
  type.normalize_measurement = NormalizeQuaternionMeasurement;
  type.make_cost = [](const Factor& factor) {
    return MakeRelativePoseSE3Cost(SE3::FromArray(factor.measurement.data()),
                                   factor.information);
  };
  type.predict_forward = [](const Factor& factor, const double* from, double* to) {
    (SE3::FromArray(from) * SE3::FromArray(factor.measurement.data())).ToArray(to);
  };
  type.predict_backward = [](const Factor& factor, const double* to, double* from) {
    (SE3::FromArray(to) * SE3::FromArray(factor.measurement.data()).Inverse()).ToArray(from);
  };
  return type;
}

}  // namespace

Status RegisterBuiltinFactors(FactorRegistry* registry) {
  CAIRN_RETURN_IF_ERROR(registry->Register(RelativePoseSE2Type()));
  CAIRN_RETURN_IF_ERROR(registry->Register(RelativePoseSE3Type()));
  return Status::Ok();
}

}  // namespace cairn
