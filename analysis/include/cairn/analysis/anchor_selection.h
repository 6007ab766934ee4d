#ifndef CAIRN_ANALYSIS_ANCHOR_SELECTION_H_
#define CAIRN_ANALYSIS_ANCHOR_SELECTION_H_

#include <vector>

#include "cairn/analysis/edge_weights.h"
#include "cairn/core/factor.h"
#include "cairn/core/pose_graph.h"
#include "cairn/core/status.h"

namespace cairn {

// Anchor selection (Y. Chen's thesis; Khosoussi et al., IJRR 2019): choose k poses to give
// accurate absolute priors so that the D-optimality approximation grows the most.
//
// What anchoring means in the Laplacian: an anchor on vertex i is an isotropic absolute prior
// (translation weight a_t, rotation weight a_r), i.e. an edge from i to the fixed world frame; it
// adds a_t e_i e_i^T to the reduced translation Laplacian and a_r e_i e_i^T to the rotation one.
// (Fixing the vertex instead, Dirichlet removal of its row and column, is the limit a -> inf
// up to the constant d log a.) The objective is the D-optimality approximation with anchors S,
//   f(S) = d_t log det(L_t + a_t sum_{i in S} e_i e_i^T) + d_r log det(L_r + a_r sum e_i e_i^T),
// with L_t, L_r the reduced Laplacians of the graph as it is (its gauge vertex still removed:
// the reference frame the anchors are added to). f is monotone and submodular (log det of a
// PSD matrix plus PSD terms), so the greedy picks satisfy f(S_k) - f({}) >= (1 - 1/e) (f(S*) -
// f({})) for the best k-set S* (Nemhauser, Wolsey, Fisher 1978).
//
// Gains by the matrix determinant lemma: f(S + i) - f(S) = sum_parts d log(1 + a (M_S^-1)_ii),
// M_S = L + a sum_S e e^T. kGreedy keeps (M_S^-1)_ii of every candidate exact: from the selected
// inverse of L's factor (Takahashi), then per pick s a Sherman-Morrison update with one solve
// c = M_S^-1 e_s on a factor of M_S kept current by a rank-1 update (CHOLMOD). k picks cost two
// factorizations per part and O(k (nnz(L) + n)), memory O(nnz(L) + n).
//
// How anchors then reach the optimizer: MakeAnchorPrior turns a pick into an absolute prior
// factor (EDGE_PRIOR_SE2 / EDGE_SE3_PRIOR, or position-only EDGE_PRIOR_SE2_XY /
// EDGE_SE3_XYZ_PRIOR) with the anchor weights as isotropic information; or hold the vertex
// constant with PoseGraph::SetFixed (the Dirichlet limit).

struct AnchorOptions {
  int count = 1;                    // k, anchors to choose
  double translation_weight = 1.0;  // a_t, per metre^2
  double rotation_weight = 1.0;     // a_r, per tangent unit^2 (radian^2 SE2, delta^2 SE3)
  // kGreedyRefactorize only: stop after the first pick that ends past this many seconds (0: no
  // limit), so that the naive oracle can be timed on large graphs; fewer picks are returned.
  double max_seconds = 0.0;
  Status Validate() const;
};

enum class AnchorMethod {
  kGreedy,             // exact gains kept current by rank-1 updates of one factor: the default
  kGreedyRefactorize,  // plain greedy, every candidate's gain by refactorizing (the naive oracle)
  kExhaustive,         // every k-subset, refactorizing each: small graphs only (C(n, k) <= 2e5)
};
const char* AnchorMethodName(AnchorMethod method);

struct AnchorPick {
  VertexId id = 0;
  int index = 0;           // analysis index (GraphStructure)
  double objective = 0.0;  // f(S) after this pick
  double seconds = 0.0;    // since the selection started, when this pick was made
};

struct AnchorSelection {
  double initial_objective = 0.0;  // f({})
  // In pick order (exhaustive: ascending index, each with the final f).
  std::vector<AnchorPick> picks;
  long long gain_evaluations = 0;  // candidate gains (or subsets) evaluated
  long long factorizations = 0;
  double seconds = 0.0;
};

// Candidates are the vertices whose translation is not removed (not FIX'd, not the gauge).
// Fails on invalid options, k larger than the candidates, or an invalid structure.
Status SelectAnchors(const GraphStructure& structure, const AnchorOptions& options,
                     AnchorMethod method, AnchorSelection* selection);

// f(S) for anchors given by analysis index (by factorizing), for tests and checks.
Status AnchorObjective(const GraphStructure& structure, const AnchorOptions& options,
                       const std::vector<int>& anchors, double* objective);

enum class AnchorPriorKind { kPose, kPosition };

// An absolute prior on vertex `id` of `graph` measuring `measurement` (the vertex's ambient
// layout: SE2 [x y theta], SE3 [x y z qx qy qz qw]; a position prior reads the position only),
// information a_t I (translation) and a_r I (rotation, in the factor's error units: radians for
// SE2, q.vec() for SE3). Tags: EDGE_PRIOR_SE2, EDGE_SE3_PRIOR, EDGE_PRIOR_SE2_XY,
// EDGE_SE3_XYZ_PRIOR; the registry of `graph` must hold them (RegisterBuiltinFactors).
Status MakeAnchorPrior(const PoseGraph& graph, VertexId id, AnchorPriorKind kind,
                       const double* measurement, double translation_weight, double rotation_weight,
                       Factor* factor);

}  // namespace cairn

#endif  // CAIRN_ANALYSIS_ANCHOR_SELECTION_H_
