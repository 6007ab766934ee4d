#ifndef CAIRN_BENCHMARKS_INCREMENTAL_MAPPER_H_
#define CAIRN_BENCHMARKS_INCREMENTAL_MAPPER_H_

#include <array>

#include "benchmarks/online_replay.h"
#include "cairn/core/pose_graph.h"
#include "cairn/core/status.h"
#include "cairn/solvers/incremental_optimizer.h"

namespace cairn {
namespace internal {

// What the incremental API did over a replay, summed over its Updates.
struct IncrementalTotals {
  int updates = 0;
  int converged = 0;
  int iterations = 0;
  int relinearized_variables = 0;
  int relinearized_factors = 0;
  int reeliminations = 0;  // relinearizations that re-eliminated rows in place
  int refactorized_updates = 0;
  double max_update_seconds = 0.0;
};

// IncrementalOptimizer (the exact incremental API) as an OnlineMapper: each replay step is one
// AddVertex with the step's initial guess, its AddFactor calls and one Update.
class IncrementalMapper final : public OnlineMapper {
 public:
  IncrementalMapper(const FactorRegistry* registry, const IncrementalOptions& options,
                    const UpdateBudget& budget);
  Status AddStep(const ReplayStep& step) override;
  // Valid until the next call (one buffer).
  const double* Estimate(VertexId id) const override;
  Status Graph(PoseGraph* graph) const override;
  const IncrementalOptimizer& optimizer() const { return optimizer_; }
  const IncrementalTotals& totals() const { return totals_; }

 private:
  IncrementalOptimizer optimizer_;
  UpdateBudget budget_;
  IncrementalTotals totals_;
  mutable std::array<double, kMaxVertexAmbientSize> estimate_{};
};

}  // namespace internal
}  // namespace cairn

#endif  // CAIRN_BENCHMARKS_INCREMENTAL_MAPPER_H_
