#ifndef CAIRN_SOLVERS_COVARIANCE_H_
#define CAIRN_SOLVERS_COVARIANCE_H_

#include <functional>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "cairn/core/pose_graph.h"
#include "cairn/core/status.h"

namespace cairn {

// Marginal covariances of vertex poses at the current estimates: blocks of (J^T J)^-1 of the
// whitened, robustified problem Optimize solves (same gauge), from one block sparse Cholesky
// factorization of J^T J and its selected inverse (block_sparse_cholesky.h): about two
// factorizations' work however many vertices are asked for. Call it at the optimum; elsewhere the
// blocks are those of the linearization at the estimates.
//
// Coordinates: a perturbation of the pose in the world frame,
//   SE2  [dx dy dtheta]                    x_true = x + dx, y_true = y + dy, theta_true = theta +
//   dtheta
//   SE3  [dx dy dz dphi_x dphi_y dphi_z]   t_true = t + dt, R_true = Exp(dphi) R (dphi a rotation
//   vector) in metres and radians, so d^T covariance^-1 d is the squared Mahalanobis distance a
//   front-end gates with (the 3-sigma, 99.73% chi2 quantile: 14.16 for 3 degrees of freedom, 20.06
//   for 6). Covariances are relative to the gauge: a vertex held constant has a zero block
//   (`gauge`); a vertex whose rotation is held (one position prior, see Optimize) has zero rotation
//   rows.
struct VertexCovariance {
  VertexId id = 0;
  VertexKind kind = VertexKind::kSE2;
  bool gauge = false;          // held constant by the gauge: the block is zero
  Eigen::MatrixXd covariance;  // 3 x 3 (SE2) or 6 x 6 (SE3), symmetric
};

// The covariances of the pose vertices `ids` (empty: every pose vertex a factor uses; other
// vertices, e.g. landmarks, still shape them), in the order given. Fails naming the problem on
// an unknown id, a vertex that is not a pose ("covariance needs pose vertices"), a vertex no
// factor uses, or a rank-deficient problem (an unobservable direction beyond the gauge); `*out`
// is untouched on error.
Status ComputeMarginalCovariances(const PoseGraph& graph, const std::vector<VertexId>& ids,
                                  std::vector<VertexCovariance>* out);

struct CovarianceOptions {
  // Called at each stage with the fraction of the work done (0, 0.5, 1), for long runs.
  std::function<void(const std::string& stage, double fraction)> progress;
};

// What the computation took.
struct CovarianceReport {
  double seconds = 0.0;                // everything, problem construction included
  double factorization_seconds = 0.0;  // up to and including the Cholesky factorization
  std::string ordering;                // the elimination order's method (amd, metis)
  long factor_entries = 0;             // scalars stored in the factor
};

Status ComputeMarginalCovariances(const PoseGraph& graph, const std::vector<VertexId>& ids,
                                  const CovarianceOptions& options,
                                  std::vector<VertexCovariance>* out, CovarianceReport* report);

// The joint covariance of two vertices, [[C_ii C_ij]; [C_ji C_jj]] in the coordinates above
// (first's rows first): what gating a loop closure between them needs.
struct JointCovariance {
  VertexId first = 0;
  VertexId second = 0;
  Eigen::MatrixXd covariance;  // (size_first + size_second) square, symmetric
};

// The joint covariances of `pairs`, in the order given, with the errors of
// ComputeMarginalCovariances. A pair off the factor's pattern (vertices far apart in the
// elimination) costs one solve per column of the second vertex's block.
Status ComputeJointCovariances(const PoseGraph& graph,
                               const std::vector<std::pair<VertexId, VertexId>>& pairs,
                               std::vector<JointCovariance>* out);

// Both from one factorization: the marginals of `ids` (empty: every pose vertex) and the joint
// covariances of `pairs`. Nothing is written on error.
Status ComputeCovariances(const PoseGraph& graph, const std::vector<VertexId>& ids,
                          const std::vector<std::pair<VertexId, VertexId>>& pairs,
                          const CovarianceOptions& options,
                          std::vector<VertexCovariance>* marginals,
                          std::vector<JointCovariance>* joint, CovarianceReport* report);

// The squared Mahalanobis distance of the world-frame perturbation `error` (coordinates as
// above) under `covariance`, for gating. Coordinates with zero variance (held by the gauge) are
// left out. Fails on a size mismatch, a non-finite value or an indefinite covariance.
Status MahalanobisSquared(const VertexCovariance& covariance, const Eigen::VectorXd& error,
                          double* distance);

// How far each candidate factor's measurement lies from what `graph` predicts, weighed with the
// graph's uncertainty: r^T (I + J C J^T)^-1 r, r the candidate's whitened residual at the
// estimates, J its Jacobian and C the joint covariance of its vertices (the gauge's certain),
// both in the optimizer's tangent coordinates, without robust kernels. Below the chi-square
// quantile of the factor's error size, the candidate agrees with the map (a gate for loop closures:
// a true one that alone closes a long loop sits far from a map solved without it, but within its
// covariance). Candidates are factors of `graph`'s registry on its vertices that need not be in it
// (the graph's own factors would count twice). One factorization of J^T J, then per candidate a
// forward solve along its vertices' elimination-tree paths. Errors: as
// ComputeMarginalCovariances, and a candidate on an unknown vertex, one no factor uses, or
// of an unknown type (InvalidArgument); `*distances` is untouched on error.
Status ComputeFactorGateDistances(const PoseGraph& graph, const std::vector<Factor>& candidates,
                                  std::vector<double>* distances);

// The same for groups of the graph's own factors (indices into graph.factors()), left out:
// r^T (I - J C J^T)^-1 r over each group's stacked residuals, the group's distance from the map
// solved without it (exact for a linear model: Baarda's data snooping, for a group). Infinite
// where the rest of the graph does not determine the group's vertices. Errors as above, and
// an index out of range.
Status ComputeLeaveOutDistances(const PoseGraph& graph,
                                const std::vector<std::vector<size_t>>& groups,
                                std::vector<double>* distances);

}  // namespace cairn

#endif  // CAIRN_SOLVERS_COVARIANCE_H_
