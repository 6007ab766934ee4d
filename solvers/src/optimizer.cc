#include "cairn/solvers/optimizer.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include <ceres/problem.h>
#include <ceres/solver.h>

#include "cairn/solvers/graph_problem.h"

namespace cairn {
namespace {

double SecondsSince(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

void ConfigureSolver(const OptimizerOptions& options, ceres::Solver::Options* solver) {
  solver->linear_solver_type = ceres::SPARSE_NORMAL_CHOLESKY;
  solver->sparse_linear_algebra_library_type =
      options.sparse_library == OptimizerOptions::SparseLibrary::kSuiteSparse ? ceres::SUITE_SPARSE
                                                                              : ceres::EIGEN_SPARSE;
  switch (options.algorithm) {
    case OptimizerOptions::Algorithm::kLevenbergMarquardt:
      solver->trust_region_strategy_type = ceres::LEVENBERG_MARQUARDT;
      solver->initial_trust_region_radius = options.initial_trust_region_radius;
      break;
    case OptimizerOptions::Algorithm::kGaussNewton:
      solver->trust_region_strategy_type = ceres::LEVENBERG_MARQUARDT;
      solver->initial_trust_region_radius = solver->max_trust_region_radius;
      break;
    case OptimizerOptions::Algorithm::kDogleg:
      solver->trust_region_strategy_type = ceres::DOGLEG;
      break;
  }
  solver->max_num_iterations = options.max_iterations;
  solver->num_threads = options.num_threads;
  solver->function_tolerance = options.function_tolerance;
  solver->gradient_tolerance = options.gradient_tolerance;
  solver->parameter_tolerance = options.parameter_tolerance;
  solver->minimizer_progress_to_stdout = options.verbose;
  solver->logging_type = options.verbose ? ceres::PER_MINIMIZER_ITERATION : ceres::SILENT;
}

}  // namespace

Status OptimizerOptions::Validate() const {
  if (max_iterations < 0) return Status::InvalidArgument("max_iterations must be >= 0");
  if (!(initial_trust_region_radius > 0.0)) {
    return Status::InvalidArgument("initial_trust_region_radius must be positive");
  }
  if (num_threads < 1) return Status::InvalidArgument("num_threads must be >= 1");
  if (!(function_tolerance >= 0.0) || !(gradient_tolerance >= 0.0) || !(parameter_tolerance >= 0.0)) {
    return Status::InvalidArgument("tolerances must be non-negative numbers");
  }
  return Status::Ok();
}

Status ParseAlgorithm(const std::string& name, OptimizerOptions::Algorithm* algorithm) {
  if (name == "lm") {
    *algorithm = OptimizerOptions::Algorithm::kLevenbergMarquardt;
  } else if (name == "gn") {
    *algorithm = OptimizerOptions::Algorithm::kGaussNewton;
  } else if (name == "dogleg") {
    *algorithm = OptimizerOptions::Algorithm::kDogleg;
  } else {
    return Status::InvalidArgument("unknown solver '" + name + "' (lm, gn, dogleg)");
  }
  return Status::Ok();
}

Status ParseSparseLibrary(const std::string& name, OptimizerOptions::SparseLibrary* library) {
  if (name == "suitesparse") {
    *library = OptimizerOptions::SparseLibrary::kSuiteSparse;
  } else if (name == "eigen") {
    *library = OptimizerOptions::SparseLibrary::kEigen;
  } else {
    return Status::InvalidArgument("unknown sparse library '" + name + "' (suitesparse, eigen)");
  }
  return Status::Ok();
}

const char* AlgorithmName(OptimizerOptions::Algorithm algorithm) {
  switch (algorithm) {
    case OptimizerOptions::Algorithm::kLevenbergMarquardt: return "lm";
    case OptimizerOptions::Algorithm::kGaussNewton: return "gn";
    case OptimizerOptions::Algorithm::kDogleg: return "dogleg";
  }
  return "?";
}

const char* SparseLibraryName(OptimizerOptions::SparseLibrary library) {
  return library == OptimizerOptions::SparseLibrary::kSuiteSparse ? "suitesparse" : "eigen";
}

Status Optimize(PoseGraph* graph, const OptimizerOptions& options, OptimizerSummary* summary) {
  const auto start = std::chrono::steady_clock::now();
  CAIRN_RETURN_IF_ERROR(options.Validate());
  if (graph->factors().empty()) return Status::FailedPrecondition("the graph has no factors to optimize");
  *summary = OptimizerSummary();
  summary->vertices = static_cast<int>(graph->vertices().size());
  summary->factors = static_cast<int>(graph->factors().size());

  internal::GraphProblem problem(*graph);
  CAIRN_RETURN_IF_ERROR(problem.Build(/*robust=*/true, summary));
  const bool robust = std::any_of(graph->factors().begin(), graph->factors().end(),
                                  [](const Factor& f) { return f.robust.type != RobustKernel::Type::kNone; });
  if (robust) CAIRN_RETURN_IF_ERROR(ComputeChi2(*graph, &summary->initial_chi2));
  summary->build_seconds = SecondsSince(start);

  ceres::Solver::Options solver_options;
  ConfigureSolver(options, &solver_options);
  std::string why;
  if (!solver_options.IsValid(&why)) return Status::InvalidArgument("solver options: " + why);
  ceres::Solver::Summary ceres_summary;
  ceres::Solve(solver_options, problem.problem(), &ceres_summary);

  summary->initial_objective = 2.0 * ceres_summary.initial_cost;
  summary->final_objective = 2.0 * ceres_summary.final_cost;
  if (!robust) {
    summary->initial_chi2 = summary->initial_objective;
    summary->final_chi2 = summary->final_objective;
  }
  // No free block at all: Ceres returns without iterating (not even iteration 0).
  summary->iterations = std::max(0, static_cast<int>(ceres_summary.iterations.size()) - 1);
  summary->solve_seconds = ceres_summary.total_time_in_seconds;
  summary->termination = ceres::TerminationTypeToString(ceres_summary.termination_type);
  summary->converged = ceres_summary.termination_type == ceres::CONVERGENCE;
  summary->ceres_report = ceres_summary.FullReport();
  for (const ceres::IterationSummary& iteration : ceres_summary.iterations) {
    summary->trace.push_back({iteration.iteration, 2.0 * iteration.cost,
                              iteration.cumulative_time_in_seconds, iteration.step_is_successful});
  }
  if (ceres_summary.termination_type == ceres::FAILURE) {
    return Status::Internal("Ceres failed: " + ceres_summary.message);
  }
  problem.WriteBack(graph);
  if (robust) CAIRN_RETURN_IF_ERROR(ComputeChi2(*graph, &summary->final_chi2));
  summary->total_seconds = SecondsSince(start);
  return Status::Ok();
}

// Each factor's cost evaluated at the estimates directly (no ceres::Problem: building one costs
// more than the evaluation on large graphs).
Status ComputeChi2(const PoseGraph& graph, double* chi2) {
  double sum = 0.0;
  std::vector<const double*> blocks;
  std::vector<double> residual;
  for (size_t f = 0; f < graph.factors().size(); ++f) {
    const Factor& factor = graph.factors()[f];
    const FactorType* type = graph.registry().Find(factor.tag);
    const std::unique_ptr<ceres::CostFunction> cost = type->make_cost(factor);
    if (cost == nullptr) return Status::Internal(factor.tag + ": make_cost returned no cost function");
    CAIRN_RETURN_IF_ERROR(internal::CheckCostShape(graph.registry(), *type, *cost));
    blocks.clear();
    for (VertexId id : factor.vertices) blocks.push_back(graph.FindVertex(id)->estimate.data());
    // NaN first, so an entry the cost does not write is caught like a non-finite one.
    residual.assign(cost->num_residuals(), std::numeric_limits<double>::quiet_NaN());
    if (!cost->Evaluate(blocks.data(), residual.data(), nullptr)) {
      return Status::Internal("factor " + std::to_string(f) + " (" + factor.tag + "): evaluating its residual failed");
    }
    for (double r : residual) {
      if (!std::isfinite(r)) {
        return Status::Internal("factor " + std::to_string(f) + " (" + factor.tag + "): residual is not finite");
      }
      sum += r * r;
    }
  }
  *chi2 = sum;
  return Status::Ok();
}

}  // namespace cairn
