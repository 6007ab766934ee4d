#ifndef CAIRN_CORE_SPANNING_TREE_H_
#define CAIRN_CORE_SPANNING_TREE_H_

#include "cairn/core/pose_graph.h"
#include "cairn/core/status.h"

namespace cairn {

// Overwrites the estimates by composing measurements along a breadth-first spanning forest of
// each connected component, grown from all its fixed vertices at once (else from its lowest id
// among the vertices whose type holds_gauge, else its lowest id); fixed vertices and the root
// keep their estimates. A binary factor is a tree edge in each direction it can predict: its
// type's predict_forward (vertex 1 from vertex 0) / predict_backward (vertex 0 from vertex 1),
// or for a relative_pose type without them its variable type's compose/inverse (X_1 = X_0 * Z,
// X_0 = X_1 * Z^-1). So a landmark is placed from the first observation the tree reaches it by
// (EDGE_SE2_XY predicts the point from the pose, not back). Vertices no tree edge reaches keep
// their estimate.
Status InitializeFromSpanningTree(PoseGraph* graph);

}  // namespace cairn

#endif  // CAIRN_CORE_SPANNING_TREE_H_
