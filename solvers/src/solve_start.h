#ifndef CAIRN_SOLVERS_SRC_SOLVE_START_H_
#define CAIRN_SOLVERS_SRC_SOLVE_START_H_

#include "cairn/core/pose_graph.h"
#include "cairn/core/status.h"

namespace cairn {
namespace internal {

// What every solve of a whole graph does first: its options checked (Options::Validate), a graph
// without factors refused (FailedPrecondition), then `*summary` reset to its type's defaults with
// the graph's counts (SolveSummary::vertices, factors). On a failure `*summary` is untouched.
template <typename Options, typename Summary>
Status StartSolve(const PoseGraph& graph, const Options& options, Summary* summary) {
  CAIRN_RETURN_IF_ERROR(options.Validate());
  if (graph.factors().empty())
    return Status::FailedPrecondition("the graph has no factors to optimize");
  *summary = Summary();
  summary->vertices = static_cast<int>(graph.vertices().size());
  summary->factors = static_cast<int>(graph.factors().size());
  return Status::Ok();
}

}  // namespace internal
}  // namespace cairn

#endif  // CAIRN_SOLVERS_SRC_SOLVE_START_H_
