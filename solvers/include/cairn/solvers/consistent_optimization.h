#ifndef CAIRN_SOLVERS_CONSISTENT_OPTIMIZATION_H_
#define CAIRN_SOLVERS_CONSISTENT_OPTIMIZATION_H_

#include <cstddef>
#include <vector>

#include "cairn/core/pose_graph.h"
#include "cairn/core/status.h"
#include "cairn/solvers/loop_closure_consistency.h"
#include "cairn/solvers/solve_summary.h"

namespace cairn {

// A solve that rejects wrong loop closures before they can pull the map:
//  1. the closures that support each other (CheckLoopClosureConsistency) are solved with every
//     trusted factor from Optimize's default guess;
//  2. each loop closure is judged by its chi2 at that result, which the accepted closures hold
//     near the outlier-free optimum: below the chi-square quantile of its error size at
//     `admit_probability` it is kept, above it dropped (supported ones too: a group of wrong
//     closures supports itself but not the map);
//  3. in the first such round and once the rounds are stable, the closures left out (but not
//     those the check rejected) are also gated with the map's uncertainty
//     (ComputeFactorGateDistances): a true closure that alone closes a long loop sits far from
//     a map solved without it, but within its covariance. The gate is scaled by the variance
//     of unit weight of the kept factors (chi2 over redundancy), the noise level the data shows
//     against the one its information claims (50x lower on intel and city10000);
//  4. whenever that changes the set, it is solved again from the last result (at most
//     `max_rounds` times).
struct ConsistentOptimizationOptions {
  ConsistencyOptions consistency;
  double admit_probability = 0.9999;
  // Step 3: the closures left out whose chi2 is above the threshold, the lowest first, up to
  // this many per gate, kept when their gate distance is within the quantile at
  // `map_probability` times the variance of unit weight.
  int max_map_checks = 200;
  double map_probability = 0.9999;
  int max_rounds = 10;

  Status Validate() const;
};

struct ConsistentOptimizationSummary : SolveSummary {
  ConsistencyReport consistency;
  // Loop closures (factor indices, ascending) kept and rejected at the end.
  std::vector<size_t> kept;
  std::vector<size_t> rejected;
  int rounds = 0;  // solves after the first
  // chi2 of the kept factors (trusted and kept closures); final_chi2 is all factors'.
  double kept_chi2 = 0.0;
};

// Optimizes `graph`'s estimates in place; fails without touching the graph.
Status OptimizeRejectingInconsistent(PoseGraph* graph, const ConsistentOptimizationOptions& options,
                                     ConsistentOptimizationSummary* summary);

}  // namespace cairn

#endif  // CAIRN_SOLVERS_CONSISTENT_OPTIMIZATION_H_
