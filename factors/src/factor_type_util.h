#ifndef CAIRN_FACTORS_SRC_FACTOR_TYPE_UTIL_H_
#define CAIRN_FACTORS_SRC_FACTOR_TYPE_UTIL_H_

#include <string>
#include <vector>

#include "cairn/core/factor.h"
#include "cairn/core/factor_registry.h"
#include "cairn/core/status.h"
#include "cairn/core/vertex.h"

// What the built-in variable and factor types share (each type's descriptor is in its own file).
namespace cairn::internal {

// Normalizes the unit quaternion [qx qy qz qw] at `q` in place: renormalized unless unit to
// rounding already (then its bits are left alone, so a write-read round trip or a vertex held
// constant changes nothing); a zero or non-normalizable one is rejected with a message starting
// with `what` ("vertex", "measurement"). The norm is the same wherever `q` lives (see the .cc).
Status NormalizeQuaternion(double* q, const char* what);

// normalize_measurement of the SE3 pose factors: the measurement [x y z qx qy qz qw]'s quaternion.
Status NormalizeSE3PoseMeasurement(std::vector<double>* measurement);

// A factor type's shape, what the registry checks and the default file layout needs: its name,
// tag, vertices' variable tags and measurement and error sizes; the rest is left to fill in.
FactorType FactorShape(const char* name, const char* tag, std::vector<std::string> vertex_types,
                       int measurement_size, int error_size);

// The shape of the relative-pose factor type between two poses of `kind`, a rigid transform `Pose`
// (SE2, SE3: pose.h) whose measurement Z is vertex 1 seen from vertex 0: relative_pose, and the
// spanning tree's predictions X_1 = X_0 * Z and X_0 = X_1 * Z^-1.
template <typename Pose>
FactorType RelativePoseShape(const char* name, const char* tag, VertexKind kind) {
  FactorType type = FactorShape(name, tag, {VertexKindTag(kind), VertexKindTag(kind)},
                                AmbientSize(kind), TangentSize(kind));
  type.relative_pose = true;
  type.predict_forward = [](const Factor& factor, const double* from, double* to) {
    (Pose::FromArray(from) * Pose::FromArray(factor.measurement.data())).ToArray(to);
  };
  type.predict_backward = [](const Factor& factor, const double* to, double* from) {
    (Pose::FromArray(to) * Pose::FromArray(factor.measurement.data()).Inverse()).ToArray(from);
  };
  return type;
}

// The shape of a unary absolute factor type (a prior) on a pose of `kind`.
FactorType UnaryShape(const char* name, const char* tag, VertexKind kind, int measurement_size,
                      int error_size);

// predict_absolute of the built-in priors, which measure the leading entries of the ambient
// pose: all of it (pose priors) or the position (position priors).
void PredictMeasuredEntries(const Factor& factor, double* estimate);

}  // namespace cairn::internal

#endif  // CAIRN_FACTORS_SRC_FACTOR_TYPE_UTIL_H_
