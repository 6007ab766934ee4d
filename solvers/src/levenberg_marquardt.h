#ifndef CAIRN_SOLVERS_SRC_LEVENBERG_MARQUARDT_H_
#define CAIRN_SOLVERS_SRC_LEVENBERG_MARQUARDT_H_

#include <memory>
#include <vector>

#include "cairn/core/status.h"
#include "cairn/solvers/graph_problem.h"
#include "cairn/solvers/optimizer.h"

namespace cairn::internal {

// cairn's own sparse Levenberg-Marquardt over a built GraphProblem without robust losses: the
// normal equations J^T J (tangent-space Jacobians: each cost's Jacobian times its manifold's
// PlusJacobian) assembled block by block into a fixed pattern, analyzed once by CHOLMOD in
// `block_order` (of the free blocks) and refactorized each iteration. The trust region and its
// updates are Ceres' (TrustRegionMinimizer with LevenbergMarquardtStrategy: damping diag(J^T J)
// clamped to [1e-6, 1e32] over the radius, five invalid steps in a row fail), without Jacobi
// scaling. Where it differs from Ceres 2.1: a step within the function tolerance that lowers
// the cost is kept (Ceres stops at the point before it); the parameter tolerance compares the
// tangent step's norm, the gradient tolerance the tangent gradient's max-norm; a rejected
// step's trace entry holds the current cost; the iteration that stops the solve is counted.
// Moves the problem's parameter blocks in place and fills the summary's iteration, cost,
// timing and termination fields (initial_objective and final_objective are chi2: twice the
// cost). Refuses a problem with a robust loss (InvalidArgument): the caller leaves those to
// Ceres.
//
// LevenbergMarquardt keeps the analysis between runs: Setup once, then Run as often as the
// costs change their values but not their structure (GNC's weights, a warm restart); each Run
// starts from the blocks' current values with a fresh trust region and appends to the
// summary's trace.
class LevenbergMarquardt {
 public:
  LevenbergMarquardt();
  ~LevenbergMarquardt();  // not copyable: it owns a CHOLMOD factor

  Status Setup(const FreeBlockStructure& structure, const std::vector<int>& block_order,
               GraphProblem* problem);
  Status Run(const OptimizerOptions& options, OptimizerSummary* summary);

 private:
  class Minimizer;
  std::unique_ptr<Minimizer> minimizer_;
  bool set_up_ = false;
};

// Setup and one Run.
Status MinimizeLevenbergMarquardt(const OptimizerOptions& options,
                                  const FreeBlockStructure& structure,
                                  const std::vector<int>& block_order, GraphProblem* problem,
                                  OptimizerSummary* summary);

}  // namespace cairn::internal

#endif  // CAIRN_SOLVERS_SRC_LEVENBERG_MARQUARDT_H_
