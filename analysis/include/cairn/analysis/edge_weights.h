#ifndef CAIRN_ANALYSIS_EDGE_WEIGHTS_H_
#define CAIRN_ANALYSIS_EDGE_WEIGHTS_H_

#include <vector>

#include <Eigen/Core>

#include "cairn/core/pose_graph.h"
#include "cairn/core/status.h"

namespace cairn {

// Graph-structure analysis (Khosoussi, Huang, Dissanayake, "Novel insights into the impact of
// graph structure on SLAM", IROS 2014; Khosoussi et al., "Reliable graphs for SLAM", IJRR 2019;
// Chen, Huang, Zhao, Dissanayake, "Cramer-Rao bounds and optimal design metrics for pose-graph
// SLAM", T-RO 2021, the journal form of Y. Chen's thesis chapter) models each relative-pose
// edge by two isotropic weights: translation information w_t * I and rotation information
// w_r * I. This file turns cairn's full information matrices into those weights.
//
// Coordinates (they shift log-determinants by constants, so they are pinned here): weights are
// in the factor's error coordinates, which are also the Ceres tangent coordinates of the
// vertices, so that the weighted Laplacians are the blocks of J^T J that Ceres computes:
//   SE2: error [dx dy dtheta], tangent [x y theta] (world-frame translation, radians); weights
//        are per metre^2 and per radian^2.
//   SE3: error [t, q.vec()] (g2o), tangent [world-frame translation, delta] with Ceres'
//        quaternion update q <- [sin|delta| delta/|delta|, cos|delta|] * q, a rotation by the
//        angle 2|delta|. Near zero error q.vec() ~ theta/2 = delta, so the rotation weight taken
//        from the information in q.vec() units is the weight per delta^2. Per radian^2 (theta =
//        2 delta) it is w_r / 4, and every log-determinant in radian coordinates is lower by
//        3 log 4 per free vertex; cairn reports the delta-coordinate values throughout.
// The translation error is R_z^T R_i^T (t_j - t_i) - ..., an orthogonal map of the world-frame
// tangents, so isotropic translation weights give exactly w_t (e_i - e_j)(e_i - e_j)^T (x) I.

// How an information matrix Omega = [[T, C], [C^T, R]] (translation block T first) becomes
// (w_t, w_r).
enum class WeightRule {
  // w_t = det(T)^(1/d_t), w_r = det(R)^(1/d_r): an isotropic model with the same determinant
  // per block, so for block-diagonal Omega a spanning tree's log-det is reproduced exactly.
  // The default for the D-optimality approximation.
  kGeometricMean,
  // w_t = trace(T) / d_t, w_r = trace(R) / d_r: preserves the trace (T-optimality).
  kTraceMean,
  // (w_t, w_r) = c * (lambda_min(T), lambda_min(R)), the largest multiple of that pair with Omega
  // >= blockdiag(w_t I, w_r I) (a valid, not the only maximal, pair): c = lambda_min(S^-1 Omega
  // S^-1), S = blockdiag(sqrt(lambda_min(T)) I, sqrt(lambda_min(R)) I); c = 1 for block-diagonal
  // Omega. Then J^T Omega J >= J^T W J for every Jacobian, which makes the D-optimality lower bound
  // a bound on the exact FIM.
  kLowerBound,
  // The same from above: (w_t, w_r) = c * (lambda_max(T), lambda_max(R)), c = lambda_max(...).
  kUpperBound,
};

const char* WeightRuleName(WeightRule rule);

// Weights of one information matrix of a relative-pose (or full pose prior) factor of a vertex
// kind with translation dimension d_t (2 or 3) and rotation dimension d_r (1 or 3); `information`
// must be (d_t + d_r) square, symmetric positive definite.
Status IsotropicWeights(const Eigen::MatrixXd& information, int translation_dim, WeightRule rule,
                        double* translation_weight, double* rotation_weight);

// One edge of the analysis graph: analysis vertex indices and isotropic weights.
struct WeightedEdge {
  int from = 0;
  int to = 0;
  double translation = 0.0;
  double rotation = 0.0;
};

// A pose graph as the analysis sees it. Vertices are those of the graph that some relative-pose
// factor or prior touches, in PoseGraph::vertices() order ("analysis index").
//  - edges: binary factors whose error size is the tangent size (EDGE_SE2, EDGE_SE3:QUAT, a
//    user's relative-pose factor with [translation, rotation] error);
//  - ground weights: full pose priors add (w_t, w_r) and position-only priors add w_t (their
//    isotropic weights) to the vertex's diagonal: a prior is an edge to the fixed world frame;
//  - removed vertices (Dirichlet, "reduced" Laplacian): FIX'd vertices; without any FIX'd vertex
//    or prior, the lowest id (the gauge Optimize holds constant). With position priors on fewer
//    than 2 (SE2) / 3 (SE3) vertices only the gauge vertex's rotation is removed, as Optimize
//    holds only its rotation. Position priors on more vertices (and no pose prior or FIX) leave
//    the rotation Laplacian without a reference: BuildGraphStructure fails (FailedPrecondition).
struct GraphStructure {
  VertexKind kind = VertexKind::kSE2;
  int translation_dim = 2;                 // 2 (SE2) or 3 (SE3)
  int rotation_dim = 1;                    // 1 (SE2) or 3 (SE3)
  std::vector<VertexId> ids;               // analysis index -> vertex id
  std::vector<Eigen::Vector3d> positions;  // world-frame positions (z = 0 for SE2), metres
  std::vector<WeightedEdge> edges;
  std::vector<double> ground_translation;  // per vertex, 0 without prior
  std::vector<double> ground_rotation;
  std::vector<bool> translation_removed;  // per vertex
  std::vector<bool> rotation_removed;
  int ignored_factors = 0;  // factors of other shapes (not modelled)

  int vertex_count() const { return static_cast<int>(ids.size()); }
};

// Builds the structure of `graph` with weights by `rule`. Fails on a vertex that is not a pose
// (FailedPrecondition "graph-structure analysis needs pose vertices ..."), an empty graph (no
// relative-pose factor), mixed vertex kinds, a graph disconnected through its relative-pose factors
// (its tree-connectivity is -infinity: analyze each component on its own), or one whose rotations
// are anchored by position priors alone (see above).
Status BuildGraphStructure(const PoseGraph& graph, WeightRule rule, GraphStructure* structure);

// OK when indices are in range and distinct per edge, weights finite and positive (ground
// weights finite and >= 0), the per-vertex vectors have vertex_count() entries, and every
// connected component has a removed vertex or a positive ground weight in each part (so the
// reduced Laplacians are positive definite). Structures built by hand go through this too.
Status ValidateGraphStructure(const GraphStructure& structure);

}  // namespace cairn

#endif  // CAIRN_ANALYSIS_EDGE_WEIGHTS_H_
