#ifndef CAIRN_SOLVERS_LOOP_CLOSURE_CONSISTENCY_H_
#define CAIRN_SOLVERS_LOOP_CLOSURE_CONSISTENCY_H_

#include <cstddef>
#include <cstdint>
#include <vector>

#include "cairn/core/pose_graph.h"
#include "cairn/core/status.h"

namespace cairn {

// Pairwise consistency of loop closures (after Mangelson, Dominic, Eustice and Vasudevan,
// "Pairwise Consistency Maximization", ICRA 2018), kept local: two closures a = (i1, j1) and
// b = (i2, j2) whose ends lie close along the odometry chain close a cycle
//   E = Z_b^-1 * D(i1, i2)^-1 * Z_a * D(j1, j2)   (D: the odometry composed between two poses),
// the identity when both are right. E's error (translation, rotation vector) is weighed by its
// covariance, the closures' and the odometry segments' propagated to first order; the pair is
// inconsistent when that squared Mahalanobis distance exceeds the chi-square quantile of the
// error size at `inlier_probability`. Wrong closures between random places are inconsistent
// with the true ones near them; true closures come in runs that support each other.
//
// The checked closures are the relative-pose factors (FactorType::relative_pose) between two
// SE2 or SE3 poses classified as loop closures (ClassifyEdge); the odometry chain is the
// relative-pose factors between consecutive ids, vertices ordered by id (a missing link splits
// it: closures are compared only when each pair of ends shares a piece). Every other factor
// (priors, landmarks, other odometry) is trusted and ignored here.
struct ConsistencyOptions {
  double inlier_probability = 0.9999;
  // Two closures are compared when |i1 - i2| + |j1 - j2| <= window (positions along the chain):
  // each closure with its `max_neighbours` nearest others (a closure may be compared more often,
  // as another's nearest). A short window keeps the odometry's share of the cycle's covariance
  // small, so the test stays sharp. In [1, 1000].
  int window = 10;
  int max_neighbours = 24;
  // Supported: consistent with at least this many of the closures left (two wrong closures
  // pass a weak test together more often than three).
  int min_support = 2;

  Status Validate() const;
};

struct ConsistencyReport {
  // Checked loop closures (IsCheckedLoopClosure; factor indices, ascending) by outcome.
  // Consistent: left after removing, one at a time, the closure with the most conflicts among
  // those left (fewest supports on a tie) until no two left conflict; supported ones among them
  // are consistent with at least `min_support` others left. Rejected: removed. Unchecked: no
  // pair was compared (no neighbour within the window, or no chain at an end).
  std::vector<size_t> supported;
  std::vector<size_t> unsupported;
  std::vector<size_t> rejected;
  std::vector<size_t> unchecked;
  // The supported closures grouped by mutual support (connected components of the consistent
  // pairs among them), each ascending, the largest first; a group of wrong closures from one
  // aliased place forms its own cluster.
  std::vector<std::vector<size_t>> clusters;
  int64_t pairs = 0;               // pairs compared
  int64_t inconsistent_pairs = 0;  // of them, over the threshold
  double seconds = 0.0;
};

// Whether `factor` of `graph` is a loop closure this check judges: a relative-pose factor
// between two SE2 or two SE3 poses whose ids are not consecutive.
bool IsCheckedLoopClosure(const PoseGraph& graph, const Factor& factor);

// Fails (InvalidArgument) on invalid options; a graph without loop closures gives an empty
// report.
Status CheckLoopClosureConsistency(const PoseGraph& graph, const ConsistencyOptions& options,
                                   ConsistencyReport* report);

}  // namespace cairn

#endif  // CAIRN_SOLVERS_LOOP_CLOSURE_CONSISTENCY_H_
