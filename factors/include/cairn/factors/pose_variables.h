#ifndef CAIRN_FACTORS_POSE_VARIABLES_H_
#define CAIRN_FACTORS_POSE_VARIABLES_H_

#include "cairn/core/variable_type.h"
#include "cairn/core/vertex.h"

namespace cairn {

// The pose variable types, g2o's vertex lines and cairn's VertexKind (vertex.h):
//
// VERTEX_SE2 (kVertexSE2Tag, g2o's VertexSE2): "VERTEX_SE2 id x y theta", [x y theta] in metres
// and radians, on SE2Manifold (manifolds.h). theta is kept as given (not wrapped).
VariableType PoseSE2VariableType();

// VERTEX_SE3:QUAT (kVertexSE3Tag, g2o's VertexSE3): "VERTEX_SE3:QUAT id x y z qx qy qz qw",
// on SE3Manifold. The quaternion is normalized: renormalized unless unit to rounding already
// (so writing and reading back, or a vertex held constant, changes no bit); a zero or
// non-normalizable one is rejected.
VariableType PoseSE3VariableType();

// Both compose as rigid transforms (pose.h: SE2, SE3) and hold the gauge.

}  // namespace cairn

#endif  // CAIRN_FACTORS_POSE_VARIABLES_H_
