#include "cycle_augmented_lagrangian.h"

#include <algorithm>
#include <cmath>
#include <vector>

#include <ceres/problem.h>
#include <ceres/solver.h>
#include <glog/logging.h>
#include <Eigen/Core>

namespace cairn {
namespace internal {
namespace {

// Adds the edge priors (first; against the constant block `identity`) and the loop-cycle
// factors to `ceres_problem`, which owns neither; returns the loop-cycle costs.
std::vector<LoopCycleCost*> AddToCeresProblem(CycleProblem* problem, std::vector<double>* identity,
                                              ceres::Problem* ceres_problem) {
  ceres_problem->AddParameterBlock(identity->data(), static_cast<int>(identity->size()));
  ceres_problem->SetParameterBlockConstant(identity->data());
  for (int k = 0; k < problem->edges(); ++k) {
    ceres_problem->AddParameterBlock(problem->Y(k), AmbientSize(problem->kind()),
                                     problem->manifold());
    ceres_problem->AddResidualBlock(problem->prior(k), nullptr, identity->data(), problem->Y(k));
  }
  std::vector<LoopCycleCost*> cycles;
  for (int l = 0; l < problem->constraints(); ++l) {
    std::vector<double*> blocks;
    for (const CycleStep& step : problem->steps(l)) blocks.push_back(problem->Y(step.factor));
    LoopCycleCost* cycle = problem->cycle(l);
    cycles.push_back(cycle);
    ceres_problem->AddResidualBlock(cycle, nullptr, blocks);
  }
  return cycles;
}

// The Ceres options of every round.
ceres::Solver::Options InnerSolverOptions(const CycleSolverOptions& options,
                                          const CycleProblem& problem) {
  const int d = problem.d();
  ceres::Solver::Options solver_options;
  solver_options.minimizer_type = ceres::TRUST_REGION;
  // A loop's factor couples all its edges: J^T J holds a dense block per loop, so long loops
  // make the sparse Cholesky fill quadratically; past ~4e6 coupled entries use CGNR (no J^T J).
  long long coupled = 0;
  for (int l = 0; l < problem.constraints(); ++l) {
    const long long n = static_cast<long long>(problem.steps(l).size()) * d;
    coupled += n * n;
  }
  solver_options.linear_solver_type =
      coupled > 4'000'000 ? ceres::CGNR : ceres::SPARSE_NORMAL_CHOLESKY;
  solver_options.max_num_iterations = options.max_inner_iterations;
  solver_options.function_tolerance = 1e-14;
  solver_options.gradient_tolerance = 1e-14;
  solver_options.parameter_tolerance = 1e-14;
  solver_options.initial_trust_region_radius = 1e10;
  solver_options.logging_type = ceres::SILENT;
  return solver_options;
}

// Penalty in the units of the priors' whitening: start at the mean information diagonal.
double InitialPenalty(CycleProblem* problem) {
  const int d = problem->d();
  const int e = problem->edges();
  double mu = 1.0;
  // mean whitened scale: sum of squared sqrt-information entries ~ information trace.
  Eigen::VectorXd r(d);
  Eigen::MatrixXd j(d, d);
  double trace = 0.0;
  for (int k = 0; k < e; ++k) {
    problem->EvaluatePrior(k, r.data(), j.data());
    trace += (j.transpose() * j).trace() / d;
  }
  if (e > 0) mu = trace / e;
  return mu;
}

// The edge priors were moved into Ceres: chi2 = 2 * cost minus the penalty terms, i.e. twice
// the cost of the first `edges` residual blocks.
double EdgePriorChi2(ceres::Problem& ceres_problem, int edges) {
  ceres::Problem::EvaluateOptions evaluate;
  std::vector<ceres::ResidualBlockId> ids;
  ceres_problem.GetResidualBlocks(&ids);
  ids.resize(edges);  // priors were added first
  evaluate.residual_blocks = ids;
  double cost = 0.0;
  ceres_problem.Evaluate(evaluate, &cost, nullptr, nullptr, nullptr);
  return 2.0 * cost;
}

}  // namespace

// (b) Augmented Lagrangian: round t minimizes, with Ceres on the edge manifolds,
//   sum_k |r_k|^2 + sum_l mu |c_l + lambda_l / mu|^2
// then lambda_l += mu c_l; mu grows 10x when the worst loop error fell by less than 4x.
void SolveAugmentedLagrangian(const CycleSolverOptions& options, CycleProblem* problem,
                              CycleSolverSummary* summary) {
  const int d = problem->d();
  const int e = problem->edges();
  const int c = problem->constraints();
  ceres::Problem::Options problem_options;
  problem_options.manifold_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
  problem_options.cost_function_ownership =
      ceres::DO_NOT_TAKE_OWNERSHIP;  // the CycleProblem owns them
  ceres::Problem ceres_problem(problem_options);
  std::vector<double> identity(problem->identity(),
                               problem->identity() + AmbientSize(problem->kind()));
  const std::vector<LoopCycleCost*> cycles = AddToCeresProblem(problem, &identity, &ceres_problem);
  const ceres::Solver::Options solver_options = InnerSolverOptions(options, *problem);
  double mu = InitialPenalty(problem);
  std::vector<Eigen::VectorXd> lambda(c, Eigen::VectorXd::Zero(d));
  double previous_residual = INFINITY;
  double previous_chi2 = problem->EdgeChi2();
  summary->termination = "NO_CONVERGENCE";
  Eigen::VectorXd error(d);
  for (int round = 1; round <= options.max_iterations; ++round) {
    for (int l = 0; l < c; ++l) cycles[l]->SetPenalty(std::sqrt(mu), lambda[l] / mu);
    ceres::Solver::Summary inner;
    ceres::Solve(solver_options, &ceres_problem, &inner);
    summary->inner_iterations += static_cast<int>(inner.iterations.size()) - 1;
    summary->iterations = round;
    double residual = 0.0;
    for (int l = 0; l < c; ++l) {
      problem->EvaluateConstraint(l, error.data(), nullptr);
      residual = std::max(residual, error.cwiseAbs().maxCoeff());
      lambda[l] += mu * error;
    }
    const double chi2 = EdgePriorChi2(ceres_problem, e);
    if (!std::isfinite(residual) || !std::isfinite(chi2)) {
      summary->termination = "FAILURE";
      break;
    }
    VLOG(1) << "cycle augmented lagrangian " << round << ": chi2 " << chi2 << " max loop error "
            << residual << " mu " << mu;
    const double change = std::abs(chi2 - previous_chi2);
    previous_chi2 = chi2;
    summary->edge_chi2 = chi2;
    if (residual <= options.constraint_tolerance && change <= 1e-9 * std::max(chi2, 1e-300)) {
      summary->termination = "CONVERGENCE";
      break;
    }
    if (residual > 0.25 * previous_residual) mu *= 10.0;
    previous_residual = residual;
  }
  for (LoopCycleCost* cycle : cycles) cycle->SetPenalty(1.0, Eigen::VectorXd::Zero(d));
}

}  // namespace internal
}  // namespace cairn
