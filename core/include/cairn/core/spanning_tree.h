#ifndef CAIRN_CORE_SPANNING_TREE_H_
#define CAIRN_CORE_SPANNING_TREE_H_

#include "cairn/core/pose_graph.h"
#include "cairn/core/status.h"

namespace cairn {

// Overwrites the estimates by composing measurements along a breadth-first spanning forest of
// each connected component, grown from all its fixed vertices at once (else from its lowest
// id); fixed vertices and the root keep their estimates. Uses the factor types' predict_forward/predict_backward; factors
// without them are not used as tree edges. Vertices no tree edge reaches keep their estimate.
Status InitializeFromSpanningTree(PoseGraph* graph);

}  // namespace cairn

#endif  // CAIRN_CORE_SPANNING_TREE_H_
