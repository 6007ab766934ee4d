#include "factor_type_util.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <utility>

#include <Eigen/Core>

namespace cairn::internal {

Status NormalizeQuaternion(double* q, const char* what) {
  // stableNorm: no overflow for huge components (a plain sum of squares gives inf). Eigen splits
  // the sum at the first 16-byte-aligned entry, so its last bit depends on the address: the
  // norm is always taken of a copy placed as the quaternion of a 16-byte-aligned pose array is
  // (8 bytes past a boundary), the same wherever the values live.
  alignas(16) double quaternion[5];
  std::copy(q, q + 4, quaternion + 1);
  const double norm = Eigen::Map<const Eigen::Vector4d>(quaternion + 1).stableNorm();
  if (!(norm > 1e-12) || !std::isfinite(norm)) {
    return Status::InvalidArgument(std::string(what) + " quaternion is zero or not normalizable");
  }
  // Unit to rounding already (e.g. written by cairn): leave the bits alone.
  if (std::abs(norm - 1.0) > 4 * std::numeric_limits<double>::epsilon()) {
    for (int i = 0; i < 4; ++i) q[i] /= norm;
  }
  return Status::Ok();
}

Status NormalizeSE3PoseMeasurement(std::vector<double>* measurement) {
  return NormalizeQuaternion(measurement->data() + 3, "measurement");
}

FactorType FactorShape(const char* name, const char* tag, std::vector<std::string> vertex_types,
                       int measurement_size, int error_size) {
  FactorType type;
  type.name = name;
  type.tag = tag;
  type.vertex_types = std::move(vertex_types);
  type.measurement_size = measurement_size;
  type.error_size = error_size;
  return type;
}

FactorType UnaryShape(const char* name, const char* tag, VertexKind kind, int measurement_size,
                      int error_size) {
  FactorType type = FactorShape(name, tag, {VertexKindTag(kind)}, measurement_size, error_size);
  type.is_absolute = true;
  return type;
}

void PredictMeasuredEntries(const Factor& factor, double* estimate) {
  std::copy(factor.measurement.begin(), factor.measurement.end(), estimate);
}

}  // namespace cairn::internal
