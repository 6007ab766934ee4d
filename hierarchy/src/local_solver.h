#ifndef CAIRN_HIERARCHY_SRC_LOCAL_SOLVER_H_
#define CAIRN_HIERARCHY_SRC_LOCAL_SOLVER_H_

#include <cstdint>
#include <memory>
#include <vector>

#include <ceres/cost_function.h>
#include <ceres/loss_function.h>
#include <Eigen/Core>

#include "cairn/core/status.h"
#include "cairn/core/vertex.h"

namespace cairn {
namespace internal {

// A lean Gauss-Newton solver for the hierarchy's many small problems (coarse edges, the top
// level, refinement regions). Building a ceres::Problem per coarse edge costs more than solving
// it; here each factor's cairn cost function (residual = U e) is evaluated directly, its ambient
// Jacobians mapped to the tangent space by cairn's manifolds (SE2: identity; SE3: Ceres'
// EigenQuaternionManifold, a left-multiplied exponential map, i.e. world-frame perturbations as
// ComputeMarginalCovariances uses), and the normal equations solved by a dense LLT (small
// problems) or Eigen's SimplicialLLT with AMD ordering (large ones).
struct LocalFactor {
  const ceres::CostFunction* cost = nullptr;  // not owned
  std::vector<int> variables;                 // indices into LocalProblem::poses, block order
  // Its robust kernel (not owned; null: the squared loss). Gauss-Newton then reweights it as
  // the incremental optimizer does (iteratively reweighted least squares: the weight rho'(|r|^2)
  // at the linearization point), and its chi2 below is rho(|r|^2).
  const ceres::LossFunction* loss = nullptr;
};

struct LocalProblem {
  VertexKind kind = VertexKind::kSE2;
  std::vector<double*> poses;  // ambient arrays, not owned, changed in place by GaussNewton
  std::vector<char> held;      // same size as poses: held constant
  std::vector<LocalFactor> factors;
};

struct GaussNewtonResult {
  double initial_chi2 = 0.0;
  double final_chi2 = 0.0;
  int iterations = 0;  // accepted steps
};

// What repeated GaussNewton runs on one problem of unchanged structure (same poses, held flags
// and factors' variables; estimates and cost functions may change) can keep between runs: the
// sparse Hessian's pattern, where each factor's entries go in it, and the symbolic Cholesky
// analysis (AMD ordering, elimination tree). The caller names the structure with a key that
// changes whenever the structure does; a run with another key (or another problem size)
// rebuilds. Dense problems (small) keep nothing.
class GaussNewtonCache {
 public:
  GaussNewtonCache();
  ~GaussNewtonCache();
  GaussNewtonCache(const GaussNewtonCache&) = delete;
  GaussNewtonCache& operator=(const GaussNewtonCache&) = delete;
  struct State;
  std::unique_ptr<State> state;
};

// chi2 = sum over the factors of |r|^2, or rho(|r|^2) for a factor with a robust kernel.
double LocalChi2(const LocalProblem& problem);
// One factor's chi2 (0 if its cost function fails to evaluate, as LocalChi2 skips it).
double LocalFactorChi2(const LocalProblem& problem, int factor);

// Up to `max_iterations` Gauss-Newton steps; a step that raises chi2 is undone and ends the run,
// as does a relative decrease below `relative_tolerance`. Fails if the normal equations are
// singular (a free direction: missing gauge or an unconstrained variable). With `cache`, the
// sparse structure is reused from the last run with the same `structure_key` (see
// GaussNewtonCache). With `factor_chi2`, it receives each factor's chi2 at the final estimates.
Status GaussNewton(const LocalProblem& problem, int max_iterations, double relative_tolerance,
                   GaussNewtonResult* result, GaussNewtonCache* cache = nullptr,
                   uint64_t structure_key = 0, std::vector<double>* factor_chi2 = nullptr);

// GaussNewton (no cache), then LocalMarginalCovariance of poses[variable] at the final
// estimates from the run's last linearization and symbolic analysis instead of new ones.
Status GaussNewtonWithMarginal(const LocalProblem& problem, int max_iterations,
                               double relative_tolerance, int variable, GaussNewtonResult* result,
                               Eigen::MatrixXd* covariance);

// Marginal covariance (tangent coordinates, TangentSize x TangentSize) of poses[variable] at the
// current estimates: the block of the inverse Gauss-Newton Hessian (robust factors weighted by
// rho', as in ComputeMarginalCovariances). Fails if singular, e.g. when a Tukey kernel's zero
// weight leaves a variable without information.
Status LocalMarginalCovariance(const LocalProblem& problem, int variable,
                               Eigen::MatrixXd* covariance);

// Tangent Jacobian (residuals x TangentSize) of `cost` w.r.t. parameter block `block`, at `poses`.
Status TangentJacobian(VertexKind kind, const ceres::CostFunction& cost,
                       const std::vector<const double*>& poses, int block,
                       Eigen::MatrixXd* jacobian, Eigen::VectorXd* residual);

// x <- x (+) delta on the vertex manifold (tangent delta).
void ManifoldPlus(VertexKind kind, double* x, const double* delta);

}  // namespace internal
}  // namespace cairn

#endif  // CAIRN_HIERARCHY_SRC_LOCAL_SOLVER_H_
