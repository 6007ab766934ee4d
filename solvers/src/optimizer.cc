#include "cairn/solvers/optimizer.h"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include <ceres/ordered_groups.h>
#include <ceres/problem.h>
#include <ceres/solver.h>

#include "cairn/core/enum_names.h"
#include "cairn/solvers/fill_reducing_ordering.h"
#include "cairn/solvers/graph_problem.h"
#include "levenberg_marquardt.h"
#include "solve_start.h"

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

// The elimination order of the free vertices (ChooseEliminationOrder with `method`), with the
// structure it orders.
Status ChooseOrder(internal::GraphProblem& problem, internal::OrderingMethod method,
                   internal::FreeBlockStructure* structure, internal::EliminationOrder* order,
                   OptimizerSummary* summary) {
  const auto start = std::chrono::steady_clock::now();
  *structure = problem.ComputeFreeBlockStructure();
  double scalars = 0.0;
  for (int size : structure->tangent_sizes) scalars += size;
  const double block_size =
      structure->tangent_sizes.empty() ? 1.0 : scalars / structure->tangent_sizes.size();
  CAIRN_RETURN_IF_ERROR(
      internal::ChooseEliminationOrder(structure->adjacency, block_size, method, order));
  summary->ordering = order->method == "metis" ? "metis" : "amd";
  summary->ordering_seconds = SecondsSince(start);
  return Status::Ok();
}

// Hands a nested-dissection order to Ceres as one elimination group per parameter block (Ceres
// keeps the groups' order); where AMD won, Ceres' own AMD is left in place.
void GiveOrderToCeres(internal::GraphProblem& problem,
                      const internal::FreeBlockStructure& structure,
                      const internal::EliminationOrder& order, ceres::Solver::Options* solver) {
  if (order.method != "metis") return;
  auto groups = std::make_shared<ceres::ParameterBlockOrdering>();
  for (size_t k = 0; k < order.order.size(); ++k) {
    groups->AddElementToGroup(structure.pointers[order.order[k]], static_cast<int>(k));
  }
  // Constant blocks belong to the ordering too; Ceres drops them before solving.
  std::vector<double*> all;
  problem.problem()->GetParameterBlocks(&all);
  const int last = static_cast<int>(order.order.size());
  for (double* block : all) {
    if (!groups->IsMember(block)) groups->AddElementToGroup(block, last);
  }
  solver->linear_solver_ordering = groups;
}

// Ceres' minimizer on the built problem.
Status SolveWithCeres(const ceres::Solver::Options& solver_options, internal::GraphProblem& problem,
                      OptimizerSummary* summary) {
  std::string why;
  if (!solver_options.IsValid(&why)) return Status::InvalidArgument("solver options: " + why);
  ceres::Solver::Summary ceres_summary;
  ceres::Solve(solver_options, problem.problem(), &ceres_summary);
  summary->minimizer = "ceres";
  summary->initial_objective = 2.0 * ceres_summary.initial_cost;
  summary->final_objective = 2.0 * ceres_summary.final_cost;
  // No free block at all: Ceres returns without iterating (not even iteration 0).
  summary->iterations = std::max(0, static_cast<int>(ceres_summary.iterations.size()) - 1);
  summary->solve_seconds = ceres_summary.total_time_in_seconds;
  summary->preprocessor_seconds = ceres_summary.preprocessor_time_in_seconds;
  summary->minimizer_seconds = ceres_summary.minimizer_time_in_seconds;
  summary->linear_solver_seconds = ceres_summary.linear_solver_time_in_seconds;
  summary->linear_solves = ceres_summary.num_linear_solves;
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
  return Status::Ok();
}

// Optimize's solve from the graph's estimates as they are (its guess applied); `start` is when
// Optimize began.
Status SolveFromEstimates(const OptimizerOptions& options,
                          std::chrono::steady_clock::time_point start, PoseGraph* target,
                          OptimizerSummary* summary) {
  internal::GraphProblem problem(*target);
  CAIRN_RETURN_IF_ERROR(problem.Build(/*robust=*/true, summary));
  const bool robust =
      std::any_of(target->factors().begin(), target->factors().end(),
                  [](const Factor& f) { return f.robust.type != RobustKernel::Type::kNone; });
  if (robust) CAIRN_RETURN_IF_ERROR(ComputeChi2(*target, &summary->initial_chi2));

  ceres::Solver::Options solver_options;
  ConfigureSolver(options, &solver_options);
  summary->ordering = "ceres";
  // Ceres 2.1 gives a user order to CHOLMOD only; under Eigen it runs its own AMD.
  const bool ordered = options.ordering != OptimizerOptions::Ordering::kCeres &&
                       options.sparse_library == OptimizerOptions::SparseLibrary::kSuiteSparse;
  internal::FreeBlockStructure structure;
  internal::EliminationOrder order;
  if (ordered) {
    const internal::OrderingMethod method =
        options.ordering == OptimizerOptions::Ordering::kNestedDissection
            ? internal::OrderingMethod::kNestedDissection
            : internal::OrderingMethod::kAuto;
    CAIRN_RETURN_IF_ERROR(ChooseOrder(problem, method, &structure, &order, summary));
  }
  summary->build_seconds = SecondsSince(start) - summary->initial_guess.seconds;
  // cairn's minimizer where it applies (docs/architecture.md, "The data flow of a solve"), else
  // Ceres'.
  const bool own = options.minimizer == OptimizerOptions::Minimizer::kAuto && ordered && !robust &&
                   options.algorithm != OptimizerOptions::Algorithm::kDogleg && !options.verbose &&
                   options.num_threads == 1 && !structure.pointers.empty();
  if (own) {
    summary->minimizer = "cairn";
    CAIRN_RETURN_IF_ERROR(
        internal::MinimizeLevenbergMarquardt(options, structure, order.order, &problem, summary));
  } else {
    if (ordered) GiveOrderToCeres(problem, structure, order, &solver_options);
    CAIRN_RETURN_IF_ERROR(SolveWithCeres(solver_options, problem, summary));
  }
  if (!robust) {
    summary->initial_chi2 = summary->initial_objective;
    summary->final_chi2 = summary->final_objective;
  }
  problem.WriteBack(target);
  if (robust) CAIRN_RETURN_IF_ERROR(ComputeChi2(*target, &summary->final_chi2));
  summary->total_seconds = SecondsSince(start);
  return Status::Ok();
}

}  // namespace

constexpr internal::EnumName<OptimizerOptions::Ordering> kOrderingNames[] = {
    {OptimizerOptions::Ordering::kAuto, "auto"},
    {OptimizerOptions::Ordering::kCeres, "ceres"},
    {OptimizerOptions::Ordering::kNestedDissection, "metis"}};

CAIRN_ENUM_NAME_FUNCTIONS(OptimizerOptions::Ordering, kOrderingNames, "ordering", ParseOrdering,
                          OrderingName)

constexpr internal::EnumName<OptimizerOptions::Minimizer> kMinimizerNames[] = {
    {OptimizerOptions::Minimizer::kAuto, "auto"}, {OptimizerOptions::Minimizer::kCeres, "ceres"}};

CAIRN_ENUM_NAME_FUNCTIONS(OptimizerOptions::Minimizer, kMinimizerNames, "minimizer", ParseMinimizer,
                          MinimizerName)

Status OptimizerOptions::Validate() const {
  if (max_iterations < 0) return Status::InvalidArgument("max_iterations must be >= 0");
  // Ceres' bound (its max_trust_region_radius), which cairn's minimizer keeps too.
  if (!(initial_trust_region_radius > 0.0 && initial_trust_region_radius <= 1e16)) {
    return Status::InvalidArgument("initial_trust_region_radius must be in (0, 1e16]");
  }
  if (num_threads < 1) return Status::InvalidArgument("num_threads must be >= 1");
  if (!(function_tolerance >= 0.0) || !(gradient_tolerance >= 0.0) ||
      !(parameter_tolerance >= 0.0)) {
    return Status::InvalidArgument("tolerances must be non-negative numbers");
  }
  return Status::Ok();
}

constexpr internal::EnumName<OptimizerOptions::Algorithm> kAlgorithmNames[] = {
    {OptimizerOptions::Algorithm::kLevenbergMarquardt, "lm"},
    {OptimizerOptions::Algorithm::kGaussNewton, "gn"},
    {OptimizerOptions::Algorithm::kDogleg, "dogleg"}};

CAIRN_ENUM_NAME_FUNCTIONS(OptimizerOptions::Algorithm, kAlgorithmNames, "solver", ParseAlgorithm,
                          AlgorithmName)

constexpr internal::EnumName<OptimizerOptions::SparseLibrary> kSparseLibraryNames[] = {
    {OptimizerOptions::SparseLibrary::kSuiteSparse, "suitesparse"},
    {OptimizerOptions::SparseLibrary::kEigen, "eigen"}};

CAIRN_ENUM_NAME_FUNCTIONS(OptimizerOptions::SparseLibrary, kSparseLibraryNames, "sparse library",
                          ParseSparseLibrary, SparseLibraryName)

Status Optimize(PoseGraph* graph, const OptimizerOptions& options, OptimizerSummary* summary) {
  const auto start = std::chrono::steady_clock::now();
  if (graph == nullptr) return Status::InvalidArgument("Optimize: no graph");
  OptimizerSummary unused;
  if (summary == nullptr) summary = &unused;
  CAIRN_RETURN_IF_ERROR(internal::StartSolve(*graph, options, summary));

  // The guess replaces the estimates in place; the originals come back on any failure.
  std::vector<std::array<double, kMaxVertexAmbientSize>> original;
  if (options.initial_guess != InitialGuess::kEstimates) {
    for (const Vertex& vertex : graph->vertices()) original.push_back(vertex.estimate);
    CAIRN_RETURN_IF_ERROR(ApplyInitialGuess(options.initial_guess, options.align_to_priors, graph,
                                            &summary->initial_guess));
  }
  const Status status = SolveFromEstimates(options, start, graph, summary);
  if (!status.ok() && !original.empty()) {
    for (size_t v = 0; v < original.size(); ++v) {
      const Status restored = graph->SetEstimate(graph->vertices()[v].id, original[v].data());
      (void)restored;  // the estimates it held before: valid
    }
  }
  return status;
}

// Each factor's cost evaluated at the estimates directly (no ceres::Problem: building one costs
// more than the evaluation on large graphs).
Status ComputeFactorChi2s(const PoseGraph& graph, std::vector<double>* chi2) {
  chi2->assign(graph.factors().size(), 0.0);
  std::vector<const double*> blocks;
  std::vector<double> residual;
  for (size_t f = 0; f < graph.factors().size(); ++f) {
    const Factor& factor = graph.factors()[f];
    const FactorType* type = graph.registry().Find(factor.tag);
    const std::unique_ptr<ceres::CostFunction> cost = type->make_cost(factor);
    if (cost == nullptr)
      return Status::Internal(factor.tag + ": make_cost returned no cost function");
    CAIRN_RETURN_IF_ERROR(internal::CheckCostShape(graph.registry(), *type, *cost));
    blocks.clear();
    for (VertexId id : factor.vertices) blocks.push_back(graph.FindVertex(id)->estimate.data());
    // NaN first, so an entry the cost does not write is caught like a non-finite one.
    residual.assign(cost->num_residuals(), std::numeric_limits<double>::quiet_NaN());
    if (!cost->Evaluate(blocks.data(), residual.data(), nullptr)) {
      return Status::Internal("factor " + std::to_string(f) + " (" + factor.tag +
                              "): evaluating its residual failed");
    }
    for (double r : residual) {
      if (!std::isfinite(r)) {
        return Status::Internal("factor " + std::to_string(f) + " (" + factor.tag +
                                "): residual is not finite");
      }
      (*chi2)[f] += r * r;
    }
  }
  return Status::Ok();
}

Status ComputeChi2(const PoseGraph& graph, double* chi2) {
  std::vector<double> each;
  CAIRN_RETURN_IF_ERROR(ComputeFactorChi2s(graph, &each));
  *chi2 = 0.0;
  for (double c : each) *chi2 += c;
  return Status::Ok();
}

}  // namespace cairn
