#include "cairn/factors/pose_variables.h"

#include <memory>

#include "cairn/core/manifolds.h"
#include "cairn/core/pose.h"
#include "factor_type_util.h"

namespace cairn {
namespace {

// The estimate [x y z qx qy qz qw]'s quaternion.
Status NormalizeSE3Quaternion(double* estimate) {
  return internal::NormalizeQuaternion(estimate + 3, "vertex");
}

// The variable type of the pose kind `kind`, a rigid transform `Pose` (SE2, SE3: pose.h) on
// `Manifold`: the identity transform as identity, composes as a transform, holds the gauge.
template <typename Pose, typename Manifold>
VariableType PoseVariableType(VertexKind kind) {
  VariableType type;
  type.name = VertexKindName(kind);
  type.tag = VertexKindTag(kind);
  type.ambient_size = AmbientSize(kind);
  type.tangent_size = TangentSize(kind);
  type.manifold = std::make_shared<Manifold>();
  type.identity.resize(type.ambient_size);
  Pose().ToArray(type.identity.data());
  type.compose = [](const double* a, const double* b, double* a_b) {
    (Pose::FromArray(a) * Pose::FromArray(b)).ToArray(a_b);
  };
  type.inverse = [](const double* a, double* a_inverse) {
    Pose::FromArray(a).Inverse().ToArray(a_inverse);
  };
  type.holds_gauge = true;
  return type;
}

}  // namespace

VariableType PoseSE2VariableType() { return PoseVariableType<SE2, SE2Manifold>(VertexKind::kSE2); }

VariableType PoseSE3VariableType() {
  VariableType type = PoseVariableType<SE3, SE3Manifold>(VertexKind::kSE3);
  type.normalize = NormalizeSE3Quaternion;
  return type;
}

}  // namespace cairn
