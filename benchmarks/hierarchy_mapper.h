#ifndef CAIRN_BENCHMARKS_HIERARCHY_MAPPER_H_
#define CAIRN_BENCHMARKS_HIERARCHY_MAPPER_H_

#include <memory>
#include <string>

#include "benchmarks/online_replay.h"
#include "cairn/core/pose_graph.h"
#include "cairn/core/status.h"
#include "cairn/hierarchy/hierarchy.h"
#include "cairn/hierarchy/hierarchy_options.h"
#include "cairn/solvers/optimizer.h"

namespace cairn {
namespace internal {

// HierarchyStepStats over a replay: where the online work went.
struct HierarchyUpdateTotals {
  int updates = 0;
  int top_level_optimizations = 0;  // updates that optimized the top level
  // Each count and *_seconds field summed over the updates (top_level_optimized and
  // top_level_chi2 are left as they were), field by field in HierarchyMapper::AddStep: a field
  // added to HierarchyStepStats is added there too.
  HierarchyStepStats sum;
  // Each update's phases (HierarchyStepStats' *_seconds), ms: where the per-step cost grows.
  StepTimes grouping_ms, top_level_ms, propagation_ms;
  // Each update's work counts (the same collector, counts instead of ms): coarse edges
  // recomputed, groups moved, level-0 vertices refined.
  StepTimes coarse_edges, groups_moved, refined_vertices;
  // The longest Update and its index among the updates (0-based), to see what bounds the max step.
  HierarchyStepStats slowest;
  int slowest_update = -1;
};

// The hierarchy manager (cairn/hierarchy) as an OnlineMapper: each replay step is one AddVertex
// with the step's initial guess, its AddFactor calls, and one Update (the top level optimized,
// corrections pushed down where they cross the thresholds). The hierarchy is created with the
// first vertex's kind.
class HierarchyMapper final : public OnlineMapper {
 public:
  HierarchyMapper(const FactorRegistry* registry, const HierarchyOptions& options);
  ~HierarchyMapper() override;
  Status AddStep(const ReplayStep& step) override;
  const double* Estimate(VertexId id) const override;
  // Level 0 (the input graph so far) with the manager's current estimates.
  Status Graph(PoseGraph* graph) const override;
  // The final full level-0 optimization (PoseHierarchy::OptimizeLevel0).
  Status FinalPass(const OptimizerOptions& options, OptimizerSummary* summary);
  const PoseHierarchy* hierarchy() const;  // null before the first step
  const HierarchyUpdateTotals& totals() const;
  // Levels and their sizes, e.g. "3 levels: 10000 / 2106 / 512 nodes".
  std::string Describe() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// "3 levels: 10000 / 2106 / 512 nodes".
std::string DescribeLevels(const PoseHierarchy& hierarchy);

}  // namespace internal
}  // namespace cairn

#endif  // CAIRN_BENCHMARKS_HIERARCHY_MAPPER_H_
