#ifndef CAIRN_HIERARCHY_COARSE_EDGE_H_
#define CAIRN_HIERARCHY_COARSE_EDGE_H_

#include <vector>

#include "cairn/core/factor.h"
#include "cairn/core/pose_graph.h"
#include "cairn/core/status.h"

namespace cairn {

// A coarse edge (HOG-Man, item 2): the sub-problem made of `vertices` of `graph` and every
// non-absolute factor whose vertices all lie in `vertices` is optimized by `iterations`
// Gauss-Newton steps from the graph's estimates (0: none, the edge linearizes the sub-problem at
// the graph's estimates), with `from` held constant (the paper holds it at
// the origin; holding it at its estimate is the same problem moved rigidly). Then
//   measurement = from^-1 * to                      (the optimized relative pose)
//   information = inverse of to's marginal covariance, mapped into the error coordinates of
//                 `*edge`'s factor type (first order, at the measurement)
// and `*edge` is an EDGE_SE2 (SE2 vertices) or EDGE_SE3:QUAT (SE3) factor from `from` to `to`,
// found in graph.registry(). The graph is not changed. Fails on an unknown id, from == to,
// mixed vertex kinds, a sub-problem in which `to` is not connected to `from`, or a singular
// (unobservable) sub-problem.
Status ComputeCoarseEdge(const PoseGraph& graph, const std::vector<VertexId>& vertices,
                         VertexId from, VertexId to, int iterations, Factor* edge);

// A coarse prior (how absolute priors enter coarse levels; see hierarchy.h): the sub-problem of
// `vertices` with their relative factors among them and every absolute factor on them, nothing
// held, optimized by `iterations` Gauss-Newton steps; `*prior` is an EDGE_PRIOR_SE2 /
// EDGE_SE3_PRIOR factor on `representative` whose measurement is its optimized pose and whose
// information is the inverse of its marginal covariance in the prior's error coordinates.
// Fails (FailedPrecondition) when the absolute factors do not pin the sub-problem (e.g. one
// position-only prior), or as ComputeCoarseEdge.
Status ComputeCoarsePrior(const PoseGraph& graph, const std::vector<VertexId>& vertices,
                          VertexId representative, int iterations, Factor* prior);

}  // namespace cairn

#endif  // CAIRN_HIERARCHY_COARSE_EDGE_H_
