#include "cairn/factors/pose_variables.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>

#include <Eigen/Core>

#include "cairn/core/manifolds.h"
#include "cairn/core/pose.h"

namespace cairn {
namespace {

Status NormalizeSE3Quaternion(double* estimate) {
  // stableNorm: no overflow for huge components (a plain sum of squares gives inf). Eigen splits
  // the sum at the first 16-byte-aligned entry, so its last bit depends on the address: the
  // norm is always taken of a copy placed as the quaternion of a 16-byte-aligned pose array is
  // (8 bytes past a boundary), the same wherever the estimate lives.
  alignas(16) double quaternion[5];
  std::copy(estimate + 3, estimate + 7, quaternion + 1);
  const double norm = Eigen::Map<const Eigen::Vector4d>(quaternion + 1).stableNorm();
  if (!(norm > 1e-12) || !std::isfinite(norm)) {
    return Status::InvalidArgument("vertex quaternion is zero or not normalizable");
  }
  // Unit to rounding already (e.g. written by cairn): leave the bits alone, so writing and
  // reading back, or optimizing with the vertex held constant, changes nothing.
  if (std::abs(norm - 1.0) > 4 * std::numeric_limits<double>::epsilon()) {
    for (int i = 3; i < 7; ++i) estimate[i] /= norm;
  }
  return Status::Ok();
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
