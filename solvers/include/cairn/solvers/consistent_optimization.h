#ifndef CAIRN_SOLVERS_CONSISTENT_OPTIMIZATION_H_
#define CAIRN_SOLVERS_CONSISTENT_OPTIMIZATION_H_

#include <cstddef>
#include <vector>

#include "cairn/core/pose_graph.h"
#include "cairn/core/status.h"
#include "cairn/solvers/loop_closure_consistency.h"
#include "cairn/solvers/optimizer.h"
#include "cairn/solvers/solve_summary.h"

namespace cairn {

// A solve that rejects wrong loop closures before they can pull the map:
//  1. the closures that support each other (CheckLoopClosureConsistency) are solved with every
//     trusted factor from Optimize's default guess;
//  2. each small cluster of mutually supporting closures (ConsistencyReport::clusters, at most
//     `max_cluster_check` closures) is tested as a whole against the map the others make
//     (ComputeLeaveOutDistances, at `map_probability`): a group of wrong closures from one
//     aliased place supports itself but not the map. Those that fail are left out and the rest
//     solved again from their own guess, up to `max_cluster_passes` times (Baarda's data
//     snooping, cluster by cluster);
//  3. each loop closure is judged by its chi2 at the result: below the chi-square quantile of
//     its error size at `admit_probability` it is kept, above it dropped;
//  4. in the first such round and once the rounds are stable, the closures left out are also
//     gated with the map's uncertainty (ComputeFactorGateDistances, at `map_probability`): a
//     true closure that alone closes a long loop sits far from a map solved without it, but
//     within its covariance (the first gate leaves out the closures steps 1-2 rejected);
//  5. whenever that changes the set, it is solved again from the last result (at most
//     `max_rounds` times);
//  6. last, the family-wise verdict: the more closures a graph has, the more true ones exceed
//     any one quantile by chance (at 0.9999 each, about five of w10000's 54,000), so with n
//     checked closures those left out whose chi2 at the result is below the quantile of tail
//     (1 - admit_probability) / n are taken back and the set solved again from the result;
//     when none is, step 4's gate once more at this map, over every closure left out (also
//     those the pairwise check rejected and step 2 dropped); until nothing changes (at most
//     `max_rounds` solves; a closure taken back is not judged again). Only at the end: in
//     steps 3-5 the looser rule lets wrong closures near it bend the map before the others
//     have pulled it right (docs/benchmarks.md).
// The gates are scaled by the variance of unit weight of the kept factors (chi2 over
// redundancy): the noise level the data shows against the one its information claims (50x
// lower on intel and city10000); the chi2 rule is only scaled up by it.
struct ConsistentOptimizationOptions {
  ConsistencyOptions consistency;
  // Only the pairwise check: the supported loop closures (consistent with at least
  // consistency.min_support others, as in step 1) are kept and solved once with the trusted
  // factors, then the closures that alone tie two parts of that map (as in step 4) and once
  // more; every other closure is rejected and steps 2-6 are skipped. Faster; it loses the true
  // closures nothing else lies near (a long loop closed once) and keeps a group of wrong ones
  // that support each other.
  bool pairwise_only = false;
  // Every solve's options: the first (and those after left-out clusters) start from its
  // initial_guess, the others from the last result; a set that grew well beyond the last one
  // solved from initial_guess is also tried from the chordal guess before step 6.
  OptimizerOptions solve;
  double admit_probability = 0.9999;  // steps 3 and 6
  double map_probability = 0.999999;  // steps 2, 4 and 6
  // Step 2 (0 and 0: no cluster test). Groups of wrong closures larger than max_cluster_check
  // are not tested (a limit of time: each test is a forward solve with the group's rows), nor
  // are groups nothing else determines (infinite leave-out distance: kept).
  int max_cluster_check = 12;
  int max_cluster_passes = 5;
  // Steps 4 and 6: the closures left out whose chi2 is above the threshold, the lowest first, up
  // to this many per gate. A closure between two components of the kept factors is kept without a
  // gate (it is their only tie: no other factor can judge it).
  int max_map_checks = 200;
  int max_rounds = 10;  // steps 5 and 6, each

  Status Validate() const;
};

struct ConsistentOptimizationSummary : SolveSummary {
  ConsistencyReport consistency;
  // Loop closures (factor indices, ascending) kept and rejected at the end.
  std::vector<size_t> kept;
  std::vector<size_t> rejected;
  int rounds = 0;  // the solves of steps 5 and 6 (pairwise_only: the ties' solve)
  // Closures in the clusters step 2 left out (steps 3, 4 and 6 may bring some back).
  size_t dropped_clusters_closures = 0;
  // chi2 of the kept factors (trusted and kept closures); final_chi2 is all factors'.
  double kept_chi2 = 0.0;
};

// Optimizes `graph`'s estimates in place; fails without touching the graph (FailedPrecondition
// when no trusted factor or supported closure is left to judge the loop closures against, e.g.
// no odometry between consecutive ids). Judged are the loop closures IsCheckedLoopClosure
// names; every other factor (odometry, priors, landmark observations) is trusted.
Status OptimizeRejectingInconsistent(PoseGraph* graph, const ConsistentOptimizationOptions& options,
                                     ConsistentOptimizationSummary* summary);

}  // namespace cairn

#endif  // CAIRN_SOLVERS_CONSISTENT_OPTIMIZATION_H_
