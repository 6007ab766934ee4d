#ifndef CAIRN_BENCHMARKS_GRAPH_ATE_H_
#define CAIRN_BENCHMARKS_GRAPH_ATE_H_

#include <vector>

#include "cairn/core/pose_graph.h"
#include "cairn/core/status.h"
#include "cairn/toolkit/trajectory.h"
#include "cairn/toolkit/trajectory_evaluation.h"

namespace cairn {
namespace internal {

// The ATE of `estimate`'s poses against `reference`'s, paired by vertex id (translational
// errors in metres, after the `alignment` fitted on all pairs). `pairs`, if not null, receives
// the pairs in id order.
Status GraphAte(const PoseGraph& estimate, const PoseGraph& reference, AlignmentType alignment,
                AteResult* ate, std::vector<PosePair>* pairs = nullptr);

// GraphAte's rmse alone, metres.
Status GraphAteRmse(const PoseGraph& estimate, const PoseGraph& reference, AlignmentType alignment,
                    double* rmse);

}  // namespace internal
}  // namespace cairn

#endif  // CAIRN_BENCHMARKS_GRAPH_ATE_H_
