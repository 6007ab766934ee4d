#ifndef CAIRN_HIERARCHY_HIERARCHICAL_SOLVE_H_
#define CAIRN_HIERARCHY_HIERARCHICAL_SOLVE_H_

#include <string>

#include "cairn/core/pose_graph.h"
#include "cairn/core/status.h"
#include "cairn/solvers/optimizer.h"

namespace cairn {
namespace internal {

// cairn_optimize --solver=hierarchical, batch: builds the HOG-Man hierarchy over the whole graph
// (PoseHierarchy::Build: every vertex inserted in id order, the top level optimized, corrections
// propagated down), then with `final_pass` optimizes level 0 as a whole (OptimizeLevel0 with
// `options`). The graph's estimates become level 0's. `summary` is the final pass's; without it
// only chi2 before/after, sizes and the time are filled and termination is "HIERARCHY_TOP_DOWN";
// summary->initial_chi2 is the input's either way. `top_down_chi2` is level 0's chi2 after the
// hierarchy alone, `levels` its sizes ("3 levels: ..."). Fails on an empty graph, vertices of both
// kinds, or as the hierarchy does.
Status SolveHierarchical(const OptimizerOptions& options, bool final_pass, PoseGraph* graph,
                         OptimizerSummary* summary, double* top_down_chi2, std::string* levels);

}  // namespace internal
}  // namespace cairn

#endif  // CAIRN_HIERARCHY_HIERARCHICAL_SOLVE_H_
