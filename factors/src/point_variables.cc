#include "cairn/factors/point_variables.h"

namespace cairn {
namespace {

// A Euclidean point of `dimension` coordinates: no manifold, tangent = ambient, the origin as
// identity (the defaults), no compose / inverse, does not hold the gauge.
VariableType PointVariableType(const char* name, const char* tag, int dimension) {
  VariableType type;
  type.name = name;
  type.tag = tag;
  type.ambient_size = dimension;
  type.tangent_size = dimension;
  return type;
}

}  // namespace

VariableType PointXYVariableType() { return PointVariableType("XY", kPointXYTag, 2); }

VariableType PointXYZVariableType() { return PointVariableType("XYZ", kPointXYZTag, 3); }

}  // namespace cairn
