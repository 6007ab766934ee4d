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

}  // namespace

VariableType PoseSE2VariableType() {
  VariableType type;
  type.name = VertexKindName(VertexKind::kSE2);
  type.tag = kVertexSE2Tag;
  type.ambient_size = 3;
  type.tangent_size = 3;
  type.manifold = std::make_shared<SE2Manifold>();
  type.identity = {0.0, 0.0, 0.0};
  type.compose = [](const double* a, const double* b, double* a_b) {
    (SE2::FromArray(a) * SE2::FromArray(b)).ToArray(a_b);
  };
  type.inverse = [](const double* a, double* a_inverse) { SE2::FromArray(a).Inverse().ToArray(a_inverse); };
  type.holds_gauge = true;
  return type;
}

VariableType PoseSE3VariableType() {
  VariableType type;
  type.name = VertexKindName(VertexKind::kSE3);
  type.tag = kVertexSE3Tag;
  type.ambient_size = 7;
  type.tangent_size = 6;
  type.manifold = std::make_shared<SE3Manifold>();
  type.identity = {0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 1.0};
  type.normalize = NormalizeSE3Quaternion;
  type.compose = [](const double* a, const double* b, double* a_b) {
    (SE3::FromArray(a) * SE3::FromArray(b)).ToArray(a_b);
  };
  type.inverse = [](const double* a, double* a_inverse) { SE3::FromArray(a).Inverse().ToArray(a_inverse); };
  type.holds_gauge = true;
  return type;
}

}  // namespace cairn
