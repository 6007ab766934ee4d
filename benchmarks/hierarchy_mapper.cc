#include "benchmarks/hierarchy_mapper.h"

#include <algorithm>
#include <array>
#include <cstdio>

#include "cairn/hierarchy/hierarchy.h"

namespace cairn {
namespace internal {

struct HierarchyMapper::Impl {
  HierarchyOptions options;
  std::unique_ptr<PoseHierarchy> hierarchy;  // created with the first vertex's kind
  HierarchyUpdateTotals totals;
};

HierarchyMapper::HierarchyMapper(const FactorRegistry* registry, const HierarchyOptions& options)
    : OnlineMapper(registry), impl_(std::make_unique<Impl>()) {
  impl_->options = options;
}

HierarchyMapper::~HierarchyMapper() = default;

Status HierarchyMapper::AddStep(const ReplayStep& step) {
  if (impl_->hierarchy == nullptr) {
    VertexKind kind;
    CAIRN_RETURN_IF_ERROR(PoseKindOf(step.vertex, "the hierarchy", &kind));
    CAIRN_RETURN_IF_ERROR(
        PoseHierarchy::Create(impl_->options, kind, &registry(), &impl_->hierarchy));
  }
  std::array<double, kMaxVertexAmbientSize> guess{};
  CAIRN_RETURN_IF_ERROR(GuessOf(step, guess.data()));
  CAIRN_RETURN_IF_ERROR(impl_->hierarchy->AddVertex(step.vertex.id, guess.data()));
  for (const Factor& factor : step.factors)
    CAIRN_RETURN_IF_ERROR(impl_->hierarchy->AddFactor(factor));
  HierarchyStepStats stats;
  CAIRN_RETURN_IF_ERROR(impl_->hierarchy->Update(&stats));
  HierarchyUpdateTotals& totals = impl_->totals;
  ++totals.updates;
  totals.top_level_optimizations += stats.top_level_optimized ? 1 : 0;
  HierarchyStepStats& sum = totals.sum;
  sum.new_vertices += stats.new_vertices;
  sum.new_groups += stats.new_groups;
  sum.coarse_edges_recomputed += stats.coarse_edges_recomputed;
  sum.top_level_iterations += stats.top_level_iterations;
  sum.groups_moved += stats.groups_moved;
  sum.level0_vertices_moved += stats.level0_vertices_moved;
  sum.refined_vertices += stats.refined_vertices;
  sum.seconds += stats.seconds;
  sum.grouping_seconds += stats.grouping_seconds;
  sum.top_level_seconds += stats.top_level_seconds;
  sum.propagation_seconds += stats.propagation_seconds;
  totals.grouping_ms.Add(1e3 * stats.grouping_seconds);
  totals.top_level_ms.Add(1e3 * stats.top_level_seconds);
  totals.propagation_ms.Add(1e3 * stats.propagation_seconds);
  totals.coarse_edges.Add(stats.coarse_edges_recomputed);
  totals.groups_moved.Add(stats.groups_moved);
  totals.refined_vertices.Add(stats.refined_vertices);
  if (totals.slowest_update < 0 || stats.seconds > totals.slowest.seconds) {
    totals.slowest = stats;
    totals.slowest_update = totals.updates - 1;
  }
  return Status::Ok();
}

const double* HierarchyMapper::Estimate(VertexId id) const {
  return impl_->hierarchy == nullptr ? nullptr : impl_->hierarchy->NodeEstimate(0, id);
}

Status HierarchyMapper::Graph(PoseGraph* graph) const {
  if (impl_->hierarchy == nullptr) return Status::FailedPrecondition("no vertex replayed yet");
  *graph = impl_->hierarchy->level(0);
  return Status::Ok();
}

Status HierarchyMapper::FinalPass(const OptimizerOptions& options, OptimizerSummary* summary) {
  if (impl_->hierarchy == nullptr) return Status::FailedPrecondition("no vertex replayed yet");
  return impl_->hierarchy->OptimizeLevel0(options, summary);
}

const PoseHierarchy* HierarchyMapper::hierarchy() const { return impl_->hierarchy.get(); }

const HierarchyUpdateTotals& HierarchyMapper::totals() const { return impl_->totals; }

std::string HierarchyMapper::Describe() const {
  return impl_->hierarchy == nullptr ? "empty" : DescribeLevels(*impl_->hierarchy);
}

std::string DescribeLevels(const PoseHierarchy& hierarchy) {
  std::string text = std::to_string(hierarchy.num_levels()) + " levels:";
  for (int k = 0; k < hierarchy.num_levels(); ++k) {
    text += (k == 0 ? " " : " / ") + std::to_string(hierarchy.num_nodes(k));
  }
  return text + " nodes";
}

}  // namespace internal
}  // namespace cairn
