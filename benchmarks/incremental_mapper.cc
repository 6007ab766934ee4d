#include "benchmarks/incremental_mapper.h"

#include <algorithm>

namespace cairn {
namespace internal {

IncrementalMapper::IncrementalMapper(const FactorRegistry* registry,
                                     const IncrementalOptions& options, const UpdateBudget& budget,
                                     const ClosureGateOptions* gate)
    : OnlineMapper(registry), optimizer_(registry, options), budget_(budget) {
  if (gate != nullptr) gate_ = std::make_unique<OnlineClosureGate>(&optimizer_, *gate);
}

void IncrementalMapper::Count(const UpdateSummary& summary, bool converged, int iterations) {
  ++totals_.updates;
  totals_.converged += converged ? 1 : 0;
  totals_.iterations += iterations;
  totals_.relinearized_variables += summary.relinearized_variables;
  totals_.relinearized_factors += summary.relinearized_factors;
  totals_.reeliminations += summary.reeliminations;
  totals_.shortened_steps += summary.shortened_steps;
  totals_.refactorized_updates += summary.refactorized ? 1 : 0;
  totals_.max_update_seconds = std::max(totals_.max_update_seconds, summary.seconds);
}

Status IncrementalMapper::AddStep(const ReplayStep& step) {
  Vertex vertex = step.vertex;
  CAIRN_RETURN_IF_ERROR(GuessOf(step, vertex.estimate.data()));
  CAIRN_RETURN_IF_ERROR(optimizer_.AddVertex(std::move(vertex)));
  for (size_t f = 0; f < step.factors.size(); ++f) {
    const Factor& factor = step.factors[f];
    if (gate_ != nullptr && IsBinaryFactor(factor) &&
        ClassifyEdge(factor) == EdgeKind::kLoopClosure) {
      CAIRN_RETURN_IF_ERROR(gate_->Offer(factor));
      offered_factors_.push_back(step.factor_indices[f]);
      ++totals_.closures_offered;
    } else {
      CAIRN_RETURN_IF_ERROR(optimizer_.AddFactor(factor));
    }
  }
  UpdateSummary summary;
  bool converged = false;
  int iterations = 0;
  if (gate_ == nullptr) {
    CAIRN_RETURN_IF_ERROR(optimizer_.Update(budget_, &summary));
    converged = summary.converged();
    iterations = summary.iterations;
    ++totals_.optimizer_updates;
  } else {
    ClosureGateSummary gated;
    CAIRN_RETURN_IF_ERROR(gate_->Update(budget_, &gated));
    summary = gated.last_update;
    converged = gated.converged;
    iterations = gated.iterations;
    totals_.closures_revived += gated.revived;
    totals_.optimizer_updates += gated.optimizer_updates;
    totals_.gate_seconds += gated.gate_seconds;
  }
  Count(summary, converged, iterations);
  return Status::Ok();
}

const double* IncrementalMapper::Estimate(VertexId id) const {
  return optimizer_.Estimate(id, estimate_.data()).ok() ? estimate_.data() : nullptr;
}

Status IncrementalMapper::Graph(PoseGraph* graph) const { return optimizer_.ExportGraph(graph); }

}  // namespace internal
}  // namespace cairn
