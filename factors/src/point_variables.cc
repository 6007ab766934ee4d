#include "cairn/factors/point_variables.h"

namespace cairn {

VariableType PointXYVariableType() {
  VariableType type;
  type.name = "XY";
  type.tag = kPointXYTag;
  type.ambient_size = 2;
  type.tangent_size = 2;
  return type;
}

VariableType PointXYZVariableType() {
  VariableType type;
  type.name = "XYZ";
  type.tag = kPointXYZTag;
  type.ambient_size = 3;
  type.tangent_size = 3;
  return type;
}

}  // namespace cairn
