#ifndef CAIRN_FACTORS_POINT_VARIABLES_H_
#define CAIRN_FACTORS_POINT_VARIABLES_H_

#include "cairn/core/variable_type.h"

namespace cairn {

// Point landmarks, g2o's vertex lines. Euclidean (no manifold), identity = the origin; they do
// not hold the gauge (a point held constant leaves the rotation about it free) and do not
// compose.

// g2o's VERTEX_XY (VertexPointXY, g2o/types/slam2d/vertex_point_xy.{h,cpp}, registered in
// types_slam2d.cpp): "VERTEX_XY id x y", world frame, metres.
inline constexpr char kPointXYTag[] = "VERTEX_XY";
VariableType PointXYVariableType();

// g2o's VERTEX_TRACKXYZ (VertexPointXYZ, g2o/types/slam3d/vertex_pointxyz.{h,cpp}, registered
// in types_slam3d.cpp): "VERTEX_TRACKXYZ id x y z", world frame, metres.
inline constexpr char kPointXYZTag[] = "VERTEX_TRACKXYZ";
VariableType PointXYZVariableType();

}  // namespace cairn

#endif  // CAIRN_FACTORS_POINT_VARIABLES_H_
