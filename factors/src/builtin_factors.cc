#include "cairn/factors/builtin_factors.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include <Eigen/Cholesky>

#include "cairn/core/pose.h"
#include "cairn/factors/loop_cycle.h"
#include "cairn/factors/point_observation_se2.h"
#include "cairn/factors/point_observation_se3.h"
#include "cairn/factors/point_variables.h"
#include "cairn/factors/pose_prior.h"
#include "cairn/factors/pose_variables.h"
#include "cairn/factors/position_prior.h"
#include "cairn/factors/relative_pose_se2.h"
#include "cairn/factors/relative_pose_se3.h"

namespace cairn {
namespace {

FactorType RelativePoseSE2Type() {
  FactorType type;
  type.name = "relative_pose_se2";
  type.tag = kRelativePoseSE2Tag;
  type.vertex_types = {kVertexSE2Tag, kVertexSE2Tag};
  type.measurement_size = 3;
  type.error_size = 3;
  type.relative_pose = true;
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
  // Unit to rounding already (e.g. written by cairn): leave the bits alone, so a write-read
  // round trip gives the same measurement (as PoseGraph does for vertex quaternions).
  if (std::abs(norm - 1.0) <= 4 * std::numeric_limits<double>::epsilon()) return Status::Ok();
  for (int i = 0; i < 4; ++i) q[i] /= norm;
  return Status::Ok();
}

FactorType RelativePoseSE3Type() {
  FactorType type;
  type.name = "relative_pose_se3";
  type.tag = kRelativePoseSE3Tag;
  type.vertex_types = {kVertexSE3Tag, kVertexSE3Tag};
  type.measurement_size = 7;
  type.error_size = 6;
  type.relative_pose = true;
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

// A unary factor type's shape: what the default file layout needs.
FactorType UnaryShape(const char* name, const char* tag, VertexKind kind, int measurement_size,
                      int error_size) {
  FactorType type;
  type.name = name;
  type.tag = tag;
  type.vertex_types = {VertexKindTag(kind)};
  type.measurement_size = measurement_size;
  type.error_size = error_size;
  type.is_absolute = true;
  return type;
}

// The built-in priors measure the leading entries of the ambient pose: all of it (pose priors)
// or the position (position priors).
void PredictMeasuredEntries(const Factor& factor, double* estimate) {
  std::copy(factor.measurement.begin(), factor.measurement.end(), estimate);
}

FactorType PosePriorSE2Type() {
  FactorType type = UnaryShape("pose_prior_se2", kPosePriorSE2Tag, VertexKind::kSE2, 3, 3);
  type.make_cost = [](const Factor& factor) {
    return MakePosePriorSE2Cost(SE2::FromArray(factor.measurement.data()), factor.information);
  };
  type.predict_absolute = PredictMeasuredEntries;
  return type;
}

FactorType PosePriorSE3Type() {
  FactorType type = UnaryShape("pose_prior_se3", kPosePriorSE3Tag, VertexKind::kSE3, 7, 6);
  type.carries_se3_offset = true;  // "id offset_id measurement... information..."
  type.normalize_measurement = NormalizeQuaternionMeasurement;
  type.make_cost = [](const Factor& factor) {
    return MakePosePriorSE3Cost(SE3::FromArray(factor.measurement.data()), factor.information);
  };
  type.predict_absolute = PredictMeasuredEntries;
  return type;
}

FactorType PositionPriorSE2Type() {
  FactorType type = UnaryShape("position_prior_se2", kPositionPriorSE2Tag, VertexKind::kSE2, 2, 2);
  type.position_only = true;
  type.make_cost = [](const Factor& factor) {
    return MakePositionPriorSE2Cost(Eigen::Vector2d(factor.measurement[0], factor.measurement[1]),
                                    factor.information);
  };
  type.predict_absolute = PredictMeasuredEntries;
  return type;
}

FactorType PositionPriorSE3Type() {
  FactorType type = UnaryShape("position_prior_se3", kPositionPriorSE3Tag, VertexKind::kSE3, 3, 3);
  type.position_only = true;
  type.carries_se3_offset = true;
  type.make_cost = [](const Factor& factor) {
    return MakePositionPriorSE3Cost(
        Eigen::Vector3d(factor.measurement[0], factor.measurement[1], factor.measurement[2]),
        factor.information);
  };
  type.predict_absolute = PredictMeasuredEntries;
  return type;
}

}  // namespace

Status RegisterBuiltinFactors(FactorRegistry* registry) {
  CAIRN_RETURN_IF_ERROR(registry->Register(PoseSE2VariableType()));
  CAIRN_RETURN_IF_ERROR(registry->Register(PoseSE3VariableType()));
  CAIRN_RETURN_IF_ERROR(registry->Register(PointXYVariableType()));
  CAIRN_RETURN_IF_ERROR(registry->Register(PointXYZVariableType()));
  CAIRN_RETURN_IF_ERROR(registry->Register(RelativePoseSE2Type()));
  CAIRN_RETURN_IF_ERROR(registry->Register(RelativePoseSE3Type()));
  CAIRN_RETURN_IF_ERROR(registry->Register(PosePriorSE2Type()));
  CAIRN_RETURN_IF_ERROR(registry->Register(PosePriorSE3Type()));
  CAIRN_RETURN_IF_ERROR(registry->Register(PositionPriorSE2Type()));
  CAIRN_RETURN_IF_ERROR(registry->Register(PositionPriorSE3Type()));
  CAIRN_RETURN_IF_ERROR(registry->Register(PointObservationSE2Type()));
  CAIRN_RETURN_IF_ERROR(registry->Register(PointObservationSE3Type()));
  CAIRN_RETURN_IF_ERROR(RegisterLoopCycleFactors(registry));
  return Status::Ok();
}

}  // namespace cairn
