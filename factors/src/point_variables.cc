#include "cairn/factors/point_variables.h"

namespace cairn {

// Euclidean points: no compose / inverse, they do not hold the gauge.
VariableType PointXYVariableType() { return EuclideanVariableType("XY", kPointXYTag, 2); }

VariableType PointXYZVariableType() { return EuclideanVariableType("XYZ", kPointXYZTag, 3); }

}  // namespace cairn
