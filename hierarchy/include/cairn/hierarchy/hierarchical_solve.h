#ifndef CAIRN_HIERARCHY_HIERARCHICAL_SOLVE_H_
#define CAIRN_HIERARCHY_HIERARCHICAL_SOLVE_H_

#include <string>

#include "cairn/core/pose_graph.h"
#include "cairn/core/status.h"
#include "cairn/solvers/optimizer.h"

namespace cairn {
namespace internal {

// What the hierarchy did in a batch solve, beside the optimizer's summary.
struct HierarchicalSolveReport {
  double top_down_chi2 = 0.0;  // level 0's chi2 after the hierarchy alone
  // false: the top-down result raised chi2 above the input's and was discarded; the final pass
  // (or, without one, the output) starts from the input's estimates instead.
  bool top_down_kept = true;
  std::string levels;  // "3 levels: 5750 / 1059 / 126 nodes"
};

// cairn_optimize --solver=hierarchical, batch: builds the HOG-Man hierarchy over the whole graph
// (PoseHierarchy::Build: every vertex inserted in id order, the top level optimized, corrections
// propagated down), then with `final_pass` optimizes level 0 as a whole (OptimizeLevel0 with
// `options`). The top-down result is kept only when it does not raise chi2 above the input's:
// its rigid group moves can break stiff inter-group edges (a planar robot with z and roll/pitch
// information 1e4-1e5 times its yaw's, as in cubicle), and the final pass then starts from the
// better point. The graph's estimates become the result. `summary` is the final pass's; without
// it only chi2 before/after, sizes and the time are filled and termination is
// "HIERARCHY_TOP_DOWN" ("HIERARCHY_TOP_DOWN_DISCARDED": the input's estimates are returned);
// summary->initial_chi2 is the input's either way. Fails on an empty graph, vertices of both
// kinds, or as the hierarchy does.
Status SolveHierarchical(const OptimizerOptions& options, bool final_pass, PoseGraph* graph,
                         OptimizerSummary* summary, HierarchicalSolveReport* report);

}  // namespace internal
}  // namespace cairn

#endif  // CAIRN_HIERARCHY_HIERARCHICAL_SOLVE_H_
