#include "cairn/core/optimizer.h"

#include <algorithm>
#include <chrono>
#include <memory>
#include <vector>

#include <ceres/problem.h>
#include <ceres/solver.h>

#include "cairn/core/manifolds.h"

namespace cairn {
namespace {

double SecondsSince(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

// The ceres::Problem for a graph, over a contiguous copy of the estimates.
class GraphProblem {
 public:
  explicit GraphProblem(const PoseGraph& graph) : graph_(graph) {
    ceres::Problem::Options options;
    options.manifold_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
    options.enable_fast_removal = false;
    problem_ = std::make_unique<ceres::Problem>(options);
  }

  // Adds every vertex with a factor and every factor; holds gauge vertices constant.
  Status Build(OptimizerSummary* summary) {
    const std::vector<Vertex>& vertices = graph_.vertices();
    offsets_.resize(vertices.size());
    int size = 0;
    for (size_t i = 0; i < vertices.size(); ++i) {
      offsets_[i] = size;
      size += AmbientSize(vertices[i].kind);
    }
    parameters_.resize(size);
    for (size_t i = 0; i < vertices.size(); ++i) {
      std::copy(vertices[i].estimate.begin(), vertices[i].estimate.begin() + AmbientSize(vertices[i].kind),
                parameters_.begin() + offsets_[i]);
    }
    std::vector<bool> used(vertices.size(), false);
    std::vector<double*> blocks;
    for (const Factor& factor : graph_.factors()) {
      const FactorType* type = graph_.registry().Find(factor.tag);
      std::unique_ptr<ceres::CostFunction> cost = type->make_cost(factor);
      if (cost == nullptr) return Status::Internal(factor.tag + ": make_cost returned no cost function");
      CAIRN_RETURN_IF_ERROR(CheckCostShape(*type, *cost));
      blocks.clear();
      for (VertexId id : factor.vertices) {
        const int index = graph_.VertexIndex(id);
        if (!used[index]) {
          used[index] = true;
          problem_->AddParameterBlock(Block(index), AmbientSize(vertices[index].kind),
                                      ManifoldFor(vertices[index].kind));
        }
        blocks.push_back(Block(index));
      }
      problem_->AddResidualBlock(cost.release(), nullptr, blocks);
    }
    FixGauge(used, summary);
    return Status::Ok();
  }

  // Copies the free blocks back; constant and unused vertices keep their exact values.
  void WriteBack(PoseGraph* graph) const {
    for (size_t i = 0; i < graph->vertices().size(); ++i) {
      const double* block = parameters_.data() + offsets_[i];
      if (!problem_->HasParameterBlock(block) || problem_->IsParameterBlockConstant(block)) continue;
      // Estimates come from valid blocks on their manifolds, so this cannot fail.
      (void)graph->SetEstimate(graph->vertices()[i].id, block);
    }
  }

  ceres::Problem* problem() { return problem_.get(); }

 private:
  double* Block(int index) { return parameters_.data() + offsets_[index]; }

  ceres::Manifold* ManifoldFor(VertexKind kind) {
    return kind == VertexKind::kSE2 ? static_cast<ceres::Manifold*>(&se2_manifold_) : &se3_manifold_;
  }

  // A user factor whose cost does not match its declared shape would CHECK-fail inside Ceres.
  Status CheckCostShape(const FactorType& type, const ceres::CostFunction& cost) const {
    const std::vector<int32_t>& sizes = cost.parameter_block_sizes();
    bool ok = cost.num_residuals() == type.error_size && sizes.size() == type.vertex_kinds.size();
    for (size_t i = 0; ok && i < sizes.size(); ++i) ok = sizes[i] == AmbientSize(type.vertex_kinds[i]);
    if (ok) return Status::Ok();
    return Status::InvalidArgument(type.tag + ": cost function shape does not match the factor type "
                                   "(residuals = error_size, one block per vertex of its ambient size)");
  }

  void FixGauge(const std::vector<bool>& used, OptimizerSummary* summary) {
    const std::vector<Vertex>& vertices = graph_.vertices();
    const std::vector<std::vector<int>> components = graph_.ConnectedComponents();
    std::vector<int> component_of(vertices.size());
    for (size_t c = 0; c < components.size(); ++c) {
      for (int index : components[c]) component_of[index] = static_cast<int>(c);
    }
    std::vector<bool> anchored(components.size(), false);
    for (const Factor& factor : graph_.factors()) {
      if (graph_.registry().Find(factor.tag)->is_absolute) {
        anchored[component_of[graph_.VertexIndex(factor.vertices[0])]] = true;
      }
    }
    summary->components = 0;
    for (size_t c = 0; c < components.size(); ++c) {
      const int first = components[c].front();  // lowest id
      if (!used[first]) continue;                // an isolated vertex: not in the problem
      ++summary->components;
      bool has_fixed = false;
      for (int index : components[c]) {
        if (vertices[index].fixed) {
          has_fixed = true;
          problem_->SetParameterBlockConstant(Block(index));
          summary->constant_vertices.push_back(vertices[index].id);
        }
      }
      if (!has_fixed && !anchored[c]) {
        problem_->SetParameterBlockConstant(Block(first));
        summary->constant_vertices.push_back(vertices[first].id);
      }
    }
  }

  const PoseGraph& graph_;
  std::vector<double> parameters_;
  std::vector<int> offsets_;
  SE2Manifold se2_manifold_;
  SE3Manifold se3_manifold_;
  std::unique_ptr<ceres::Problem> problem_;  // last: destroyed before the blocks and manifolds
};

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

  GraphProblem problem(*graph);
  CAIRN_RETURN_IF_ERROR(problem.Build(summary));
  summary->build_seconds = SecondsSince(start);

  ceres::Solver::Options solver_options;
  ConfigureSolver(options, &solver_options);
  std::string why;
  if (!solver_options.IsValid(&why)) return Status::InvalidArgument("solver options: " + why);
  ceres::Solver::Summary ceres_summary;
  ceres::Solve(solver_options, problem.problem(), &ceres_summary);

  summary->initial_chi2 = 2.0 * ceres_summary.initial_cost;
  summary->final_chi2 = 2.0 * ceres_summary.final_cost;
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
  summary->total_seconds = SecondsSince(start);
  return Status::Ok();
}

Status ComputeChi2(const PoseGraph& graph, double* chi2) {
  OptimizerSummary unused;
  GraphProblem problem(graph);
  CAIRN_RETURN_IF_ERROR(problem.Build(&unused));
  double cost = 0.0;
  ceres::Problem::EvaluateOptions options;
  if (!problem.problem()->Evaluate(options, &cost, nullptr, nullptr, nullptr)) {
    return Status::Internal("evaluating the residuals failed");
  }
  *chi2 = 2.0 * cost;
  return Status::Ok();
}

}  // namespace cairn
