#include "benchmarks/online_replay.h"

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <numeric>

#include <ceres/solver.h>

#include "cairn/cli/timers.h"
#include "cairn/core/factor_registry.h"

namespace cairn {
namespace internal {

Status MakeReplaySteps(const PoseGraph& graph, std::vector<ReplayStep>* steps) {
  steps->clear();
  std::vector<int> order(graph.vertices().size());
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(),
            [&](int a, int b) { return graph.vertices()[a].id < graph.vertices()[b].id; });
  std::unordered_map<VertexId, int> step_of_id;
  steps->reserve(order.size());
  for (int index : order) {
    step_of_id[graph.vertices()[index].id] = static_cast<int>(steps->size());
    ReplayStep step;
    step.vertex = graph.vertices()[index];
    steps->push_back(std::move(step));
  }
  for (size_t i = 0; i < graph.factors().size(); ++i) {
    const Factor& factor = graph.factors()[i];
    if (factor.vertices.size() > 2) {
      return Status::InvalidArgument("factor " + std::to_string(i) + " (" + factor.tag +
                                     ") joins " + std::to_string(factor.vertices.size()) +
                                     " vertices: the replay handles unary and binary factors only");
    }
    const VertexId newest = *std::max_element(factor.vertices.begin(), factor.vertices.end());
    ReplayStep& step = (*steps)[step_of_id.at(newest)];
    step.factors.push_back(factor);
    step.factor_indices.push_back(i);
  }
  for (ReplayStep& step : *steps) {
    const VertexId id = step.vertex.id;
    int fallback = -1;
    for (size_t f = 0; f < step.factors.size(); ++f) {
      const Factor& factor = step.factors[f];
      if (factor.vertices.size() != 2) continue;
      const FactorType* type = graph.registry().Find(factor.tag);
      const bool forward = factor.vertices[1] == id;
      if (type == nullptr || !(forward ? type->predict_forward : type->predict_backward)) continue;
      const VertexId other = forward ? factor.vertices[0] : factor.vertices[1];
      if (other == id - 1) {
        step.guess_factor = static_cast<int>(f);
        break;
      }
      if (fallback < 0) fallback = static_cast<int>(f);
    }
    if (step.guess_factor < 0) step.guess_factor = fallback;
  }
  return Status::Ok();
}

Status InitialGuess(const ReplayStep& step, const FactorRegistry& registry,
                    const std::function<const double*(VertexId)>& current, double* guess) {
  const int size = registry.FindVariable(step.vertex.tag)->ambient_size;
  if (step.guess_factor < 0) {
    std::copy(step.vertex.estimate.begin(), step.vertex.estimate.begin() + size, guess);
    return Status::Ok();
  }
  const Factor& factor = step.factors[step.guess_factor];
  const FactorType* type = registry.Find(factor.tag);
  if (type == nullptr) return Status::NotFound("unknown factor tag " + factor.tag);
  const bool forward = factor.vertices[1] == step.vertex.id;
  const VertexId other = forward ? factor.vertices[0] : factor.vertices[1];
  const double* from = current(other);
  if (from == nullptr) {
    return Status::FailedPrecondition("vertex " + std::to_string(other) + " is not in the map yet");
  }
  if (forward) {
    type->predict_forward(factor, from, guess);
  } else {
    type->predict_backward(factor, from, guess);
  }
  return Status::Ok();
}

void StepTimes::Add(double milliseconds) { times_.push_back(milliseconds); }

double StepTimes::Total() const { return std::accumulate(times_.begin(), times_.end(), 0.0); }

double StepTimes::Average() const { return times_.empty() ? 0.0 : Total() / times_.size(); }

double StepTimes::StandardDeviation() const {
  if (times_.empty()) return 0.0;
  const double mean = Average();
  double sum = 0.0;
  for (double t : times_) sum += (t - mean) * (t - mean);
  return std::sqrt(sum / times_.size());
}

double StepTimes::Max() const {
  return times_.empty() ? 0.0 : *std::max_element(times_.begin(), times_.end());
}

double StepTimes::Percentile(double p) const {
  if (times_.empty()) return 0.0;
  std::vector<double> sorted = times_;
  const size_t rank = static_cast<size_t>(std::ceil(std::clamp(p, 0.0, 1.0) * sorted.size()));
  const size_t index = rank == 0 ? 0 : rank - 1;
  std::nth_element(sorted.begin(), sorted.begin() + index, sorted.end());
  return sorted[index];
}

ProgressBar::ProgressBar(const std::string& label, int total)
    : label_(label), total_(std::max(total, 1)), enabled_(isatty(fileno(stderr)) != 0) {}

ProgressBar::~ProgressBar() {
  if (enabled_ && last_permille_ >= 0) std::fprintf(stderr, "\n");
}

void ProgressBar::Update(int done) {
  if (!enabled_) return;
  const int permille = static_cast<int>(1000.0 * done / total_);
  if (permille / 10 == last_permille_ / 10 && done != total_) return;
  last_permille_ = permille;
  constexpr int kWidth = 40;
  const int filled = kWidth * done / total_;
  std::fprintf(stderr, "\r%s [%s%s] %3d%% %d/%d", label_.c_str(), std::string(filled, '#').c_str(),
               std::string(kWidth - filled, '.').c_str(), permille / 10, done, total_);
  std::fflush(stderr);
}

Status RunReplay(const std::vector<ReplayStep>& steps, int max_steps, const std::string& label,
                 OnlineMapper* mapper, StepTimes* times, StepTimes* cpu_times,
                 const std::function<Status(int)>& after_step) {
  const int count = max_steps > 0 ? std::min<int>(max_steps, steps.size()) : steps.size();
  ProgressBar progress(label, count);
  for (int i = 0; i < count; ++i) {
    const cli::ThreadCpuTimer cpu_timer;
    const cli::WallTimer timer;
    CAIRN_RETURN_IF_ERROR(mapper->AddStep(steps[i]).WithPrefix(
        "step " + std::to_string(i) + " (vertex " + std::to_string(steps[i].vertex.id) + ")"));
    times->Add(timer.Milliseconds());
    if (cpu_times != nullptr) cpu_times->Add(cpu_timer.Milliseconds());
    if (after_step) CAIRN_RETURN_IF_ERROR(after_step(i));
    progress.Update(i + 1);
  }
  return Status::Ok();
}

Status OnlineMapper::GuessOf(const ReplayStep& step, double* guess) const {
  return InitialGuess(
      step, *registry_, [this](VertexId id) { return Estimate(id); }, guess);
}

BaselineMapper::BaselineMapper(const FactorRegistry* registry, const BaselineOptions& options)
    : OnlineMapper(registry), options_(options) {
  ceres::Problem::Options problem_options;
  problem_options.manifold_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
  problem_ = std::make_unique<ceres::Problem>(problem_options);
}

BaselineMapper::~BaselineMapper() = default;

const double* BaselineMapper::Estimate(VertexId id) const {
  const auto it = block_of_id_.find(id);
  return it == block_of_id_.end() ? nullptr : it->second;
}

Status BaselineMapper::AddStep(const ReplayStep& step) {
  if (block_of_id_.count(step.vertex.id) != 0) {
    return Status::InvalidArgument("vertex " + std::to_string(step.vertex.id) + " added twice");
  }
  const int size = registry().FindVariable(step.vertex.tag)->ambient_size;
  auto block = std::make_unique<double[]>(size);
  CAIRN_RETURN_IF_ERROR(GuessOf(step, block.get()));
  // Build every cost first: a factor that fails leaves the problem untouched.
  std::vector<std::unique_ptr<ceres::CostFunction>> costs;
  for (const Factor& factor : step.factors) {
    const FactorType* type = registry().Find(factor.tag);
    if (type == nullptr) return Status::NotFound("unknown factor tag " + factor.tag);
    for (VertexId id : factor.vertices) {
      if (id != step.vertex.id && block_of_id_.count(id) == 0) {
        return Status::FailedPrecondition(factor.tag + " refers to vertex " + std::to_string(id) +
                                          ", not in the map yet");
      }
    }
    costs.push_back(type->make_cost(factor));
    if (costs.back() == nullptr) return Status::Internal(factor.tag + ": make_cost returned null");
  }
  double* x = block.get();
  blocks_.push_back(std::move(block));
  vertices_.push_back(step.vertex);
  block_of_id_[step.vertex.id] = x;
  problem_->AddParameterBlock(x, size,
                              IsPoseOfKind(step.vertex, VertexKind::kSE2)
                                  ? static_cast<ceres::Manifold*>(&se2_manifold_)
                                  : static_cast<ceres::Manifold*>(&se3_manifold_));
  if (step.vertex.fixed) {
    problem_->SetParameterBlockConstant(x);
    if (gauge_block_ != nullptr && !anchored_) problem_->SetParameterBlockVariable(gauge_block_);
    anchored_ = true;
  } else if (gauge_block_ == nullptr && !anchored_) {
    gauge_block_ = x;
    problem_->SetParameterBlockConstant(x);
  }
  for (size_t f = 0; f < step.factors.size(); ++f) {
    const Factor& factor = step.factors[f];
    std::vector<double*> parameters;
    for (VertexId id : factor.vertices) parameters.push_back(block_of_id_.at(id));
    problem_->AddResidualBlock(costs[f].release(), nullptr, parameters);
    factors_.push_back(factor);
    if (registry().Find(factor.tag)->is_absolute && !anchored_) {
      // An absolute factor holds the gauge (position-only priors on too few vertices leave a
      // rotation free; the baseline does not model that subtlety, the datasets have no priors).
      if (gauge_block_ != nullptr) problem_->SetParameterBlockVariable(gauge_block_);
      anchored_ = true;
    }
  }
  if (step.factors.empty()) return Status::Ok();  // nothing to optimize

  ceres::Solver::Options solver;
  solver.linear_solver_type = ceres::SPARSE_NORMAL_CHOLESKY;
  solver.sparse_linear_algebra_library_type = ceres::SUITE_SPARSE;
  solver.max_num_iterations = options_.max_iterations;
  solver.function_tolerance = options_.function_tolerance;
  solver.gradient_tolerance = options_.gradient_tolerance;
  solver.parameter_tolerance = options_.parameter_tolerance;
  solver.initial_trust_region_radius = 1e10;  // as cairn::Optimize: Gauss-Newton-like steps first
  solver.logging_type = ceres::SILENT;
  solver.num_threads = 1;
  ceres::Solver::Summary summary;
  ceres::Solve(solver, problem_.get(), &summary);
  if (summary.termination_type == ceres::FAILURE) {
    return Status::Internal("baseline solve failed: " + summary.message);
  }
  total_iterations_ += static_cast<int>(summary.iterations.size()) - 1;
  return Status::Ok();
}

Status BaselineMapper::Graph(PoseGraph* graph) const {
  for (const Vertex& vertex : vertices_) {
    CAIRN_RETURN_IF_ERROR(
        graph->AddVertex(vertex.id, vertex.tag, block_of_id_.at(vertex.id), vertex.fixed));
  }
  for (const Factor& factor : factors_) CAIRN_RETURN_IF_ERROR(graph->AddFactor(factor));
  return Status::Ok();
}

}  // namespace internal
}  // namespace cairn
