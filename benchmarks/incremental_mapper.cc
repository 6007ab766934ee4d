#include "benchmarks/incremental_mapper.h"

#include <algorithm>

namespace cairn {
namespace internal {

IncrementalMapper::IncrementalMapper(const FactorRegistry* registry,
                                     const IncrementalOptions& options, const UpdateBudget& budget)
    : OnlineMapper(registry), optimizer_(registry, options), budget_(budget) {}

Status IncrementalMapper::AddStep(const ReplayStep& step) {
  Vertex vertex = step.vertex;
  CAIRN_RETURN_IF_ERROR(GuessOf(step, vertex.estimate.data()));
  CAIRN_RETURN_IF_ERROR(optimizer_.AddVertex(std::move(vertex)));
  for (const Factor& factor : step.factors) CAIRN_RETURN_IF_ERROR(optimizer_.AddFactor(factor));
  UpdateSummary summary;
  CAIRN_RETURN_IF_ERROR(optimizer_.Update(budget_, &summary));
  ++totals_.updates;
  totals_.converged += summary.converged() ? 1 : 0;
  totals_.iterations += summary.iterations;
  totals_.relinearized_variables += summary.relinearized_variables;
  totals_.relinearized_factors += summary.relinearized_factors;
  totals_.reeliminations += summary.reeliminations;
  totals_.refactorized_updates += summary.refactorized ? 1 : 0;
  totals_.max_update_seconds = std::max(totals_.max_update_seconds, summary.seconds);
  return Status::Ok();
}

const double* IncrementalMapper::Estimate(VertexId id) const {
  return optimizer_.Estimate(id, estimate_.data()).ok() ? estimate_.data() : nullptr;
}

Status IncrementalMapper::Graph(PoseGraph* graph) const { return optimizer_.ExportGraph(graph); }

}  // namespace internal
}  // namespace cairn
