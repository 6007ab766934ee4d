#ifndef CAIRN_BENCHMARKS_INCREMENTAL_MAPPER_H_
#define CAIRN_BENCHMARKS_INCREMENTAL_MAPPER_H_

#include <array>
#include <memory>
#include <vector>

#include "benchmarks/online_replay.h"
#include "cairn/core/pose_graph.h"
#include "cairn/core/status.h"
#include "cairn/solvers/incremental_optimizer.h"
#include "cairn/solvers/online_closure_gate.h"

namespace cairn {
namespace internal {

// What the incremental API did over a replay, summed over its steps (with the closure gate, a
// step's iterations are those of all its optimizer Updates, converged only if all converged;
// the other Update fields are its last one's).
struct IncrementalTotals {
  int updates = 0;
  int converged = 0;
  int iterations = 0;
  int relinearized_variables = 0;
  int relinearized_factors = 0;
  int reeliminations = 0;   // relinearizations that re-eliminated rows in place
  int shortened_steps = 0;  // steps taken back and halved (they ran away)
  int refactorized_updates = 0;
  double max_update_seconds = 0.0;
  // With the closure gate: its verdicts and time, summed.
  int closures_offered = 0;
  int closures_revived = 0;
  int optimizer_updates = 0;
  double gate_seconds = 0.0;
};

// IncrementalOptimizer (the exact incremental API) as an OnlineMapper: each replay step is one
// AddVertex with the step's initial guess, its AddFactor calls and one Update. With `gate`
// (may be null), the step's loop closures (binary factors between non-consecutive ids) are
// offered to an OnlineClosureGate instead, and the step ends with the gate's Update.
class IncrementalMapper final : public OnlineMapper {
 public:
  IncrementalMapper(const FactorRegistry* registry, const IncrementalOptions& options,
                    const UpdateBudget& budget, const ClosureGateOptions* gate = nullptr);
  Status AddStep(const ReplayStep& step) override;
  // Valid until the next call (one buffer).
  const double* Estimate(VertexId id) const override;
  Status Graph(PoseGraph* graph) const override;
  const IncrementalOptimizer& optimizer() const { return optimizer_; }
  const IncrementalTotals& totals() const { return totals_; }
  // With the gate: its closures (null without), and each one's index in the replayed graph.
  const OnlineClosureGate* gate() const { return gate_.get(); }
  const std::vector<size_t>& offered_factors() const { return offered_factors_; }

 private:
  // Sums a step into totals_: `summary` its (last) Update, `converged` and `iterations` over
  // all of the step's Updates.
  void Count(const UpdateSummary& summary, bool converged, int iterations);

  IncrementalOptimizer optimizer_;
  std::unique_ptr<OnlineClosureGate> gate_;
  std::vector<size_t> offered_factors_;  // by gate ticket
  UpdateBudget budget_;
  IncrementalTotals totals_;
  mutable std::array<double, kMaxVertexAmbientSize> estimate_{};
};

}  // namespace internal
}  // namespace cairn

#endif  // CAIRN_BENCHMARKS_INCREMENTAL_MAPPER_H_
