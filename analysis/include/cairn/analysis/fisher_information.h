#ifndef CAIRN_ANALYSIS_FISHER_INFORMATION_H_
#define CAIRN_ANALYSIS_FISHER_INFORMATION_H_

#include "cairn/analysis/edge_weights.h"
#include "cairn/core/pose_graph.h"
#include "cairn/core/status.h"

namespace cairn {

// D-optimality (log det of the Fisher information matrix, FIM) of a pose graph: the graph-
// structure approximation, bounds, and the exact value at the current estimate.
//
// Model (Khosoussi, Huang, Dissanayake, IROS 2014 and "Reliable graphs for SLAM", IJRR 2019, for
// SE(2); Chen, Huang, Zhao, Dissanayake, T-RO 2021, for SE(3) with isotropic Langevin rotation
// noise). With isotropic weights the reduced FIM in tangent coordinates (edge_weights.h) is
//   F = [[L_t (x) I_dt, C], [C^T, L_r (x) I_dr + D]]
// where L_t, L_r are the reduced weighted Laplacians and C, D come from the translation error's
// dependence on the rotation of the edge's first vertex i: per edge, J = 2 R^T [t_j - t_i]_x
// (SE3, Ceres' half-angle delta) or R^T J_90 (t_j - t_i) (SE2), D = sum J^T w_t J, block-
// diagonal: D_ii = w_t |t_j - t_i|^2 (SE2), 4 w_t (|d|^2 I - d d^T) with d = t_j - t_i (SE3).
// Since the translation rows alone give a PSD matrix [[L_t (x) I, C], [C^T, D]], its Schur
// complement D - C^T (L_t (x) I)^-1 C is PSD, so the Schur complement S of F satisfies
//   L_r (x) I  <=  S  <=  L_r (x) I + D,
// and with log det F = d_t tau_t + log det S:
//   d_t tau_t + d_r tau_r  <=  log det F  <=  d_t tau_t + log det(L_r (x) I + D).
// The left side is the literature's approximation ("2 tau_p + tau_theta" in 2D, "3 tau_p + 3
// tau_theta" in 3D); IJRR 2019 closes the right side further with the spectrum of L_r
// (log det(L_r + D) <= tau_r + n log(1 + delta_max / lambda_min(L_r))); cairn keeps the
// tighter log det(L_r (x) I + D), computed by the same sparse Cholesky.
//
// The bounds hold for the exact FIM J^T Omega J (not just the isotropic model) because they are
// computed with WeightRule::kLowerBound / kUpperBound weights (Omega >= or <= blockdiag(w_t I,
// w_r I)) and the translation rows are exact in the model (world-frame tangents, D from the
// estimate's positions). SE2: both bounds are rigorous at any estimate (rotation rows exactly -1,
// +1). SE3: the q.vec() rows of an edge with error quaternion q are -+M R_a with R_a orthogonal
// and M = q_w I - [q_v]_x, M^T M = I - q_v q_v^T (eigenvalues 1, 1, q_w^2), so they add between
// q_w^2 and 1 times the model's rotation term: the upper bound is rigorous at any estimate, the
// lower bound only to first order in the rotation residuals (it holds at the optimum of every
// dataset and test graph; a rigorous one would scale w_r by min q_w^2). Factors the model does
// not cover (GraphStructure::ignored_factors) are in the exact value but not in the bounds.
struct DOptimality {
  double approximation = 0.0;    // d_t tau_t + d_r tau_r with the WeightRule given
  double lower = 0.0;            // d_t tau_t + d_r tau_r with kLowerBound weights
  double upper = 0.0;            // d_t tau_t + log det(L_r (x) I + D) with kUpperBound weights
  double translation_tau = 0.0;  // tau_t, tau_r of the approximation's weights
  double rotation_tau = 0.0;
  int dimension = 0;  // rows of the reduced FIM: d_t * (free translations) + d_r * (free rotations)
};

Status ComputeDOptimality(const PoseGraph& graph, WeightRule rule, DOptimality* d_optimality);

// The exact log det of the FIM at the current estimate: J^T J of the Ceres problem Optimize
// solves (residuals U e with U^T U = Omega, so J^T J = sum J^T Omega J; no robust kernels), from
// ceres::Problem::Evaluate with the gauge-held vertices left out, by sparse Cholesky (AMD).
// Tangent coordinates are Ceres': SE2 [x y theta]; SE3 [world translation, delta] with rotation
// angle 2|delta| (edge_weights.h), so it compares with DOptimality directly. Fails when J^T J is
// singular (an unobservable direction, e.g. a disconnected graph or a position-only gauge).
// `dimension` (may be null) is its size.
Status ComputeExactFisherLogDeterminant(const PoseGraph& graph, double* log_det, int* dimension);

}  // namespace cairn

#endif  // CAIRN_ANALYSIS_FISHER_INFORMATION_H_
