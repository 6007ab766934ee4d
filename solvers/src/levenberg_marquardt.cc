#include "levenberg_marquardt.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <string>

#include <ceres/cost_function.h>
#include <ceres/manifold.h>

#include "block_normal_equations.h"
#include "cairn/core/factor_registry.h"

namespace cairn::internal {
namespace {

using Clock = std::chrono::steady_clock;
using RowMajor = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

double SecondsSince(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

// Ceres' Levenberg-Marquardt constants (TrustRegionMinimizer, LevenbergMarquardtStrategy).
constexpr double kMaxRadius = 1e16;
constexpr double kMinRadius = 1e-32;
constexpr double kMinDiagonal = 1e-6;
constexpr double kMaxDiagonal = 1e32;
constexpr double kMinRelativeDecrease = 1e-3;
constexpr int kMaxInvalidSteps = 5;

struct FreeBlock {
  double* values;
  int ambient_size;
  int tangent_size;
  const ceres::Manifold* manifold;  // null: Euclidean
  int offset;                       // in the tangent vector
  int backup_offset;                // in the saved ambient values
};

struct Residual {
  const ceres::CostFunction* cost;
  std::vector<double*> parameters;
  std::vector<int> free_blocks;  // per parameter: its free block, -1 constant
  std::vector<int> pair_slots;   // per (a, b) with free_blocks[a] >= free_blocks[b]: H's slot
};

}  // namespace

class LevenbergMarquardt::Minimizer {
 public:
  Status Setup(const FreeBlockStructure& structure, const std::vector<int>& block_order,
               GraphProblem* problem);
  Status Run(const OptimizerOptions& options, Clock::time_point start, OptimizerSummary* summary);

 private:
  // Cost 1/2 sum |r|^2 at the blocks' values; with `linearize`, also J^T J into the normal
  // equations and J^T r into gradient_. False when a cost fails or is not finite.
  bool Evaluate(bool linearize, double* cost);
  // The blocks' values <- saved values (+) step.
  void MoveBy(const Eigen::VectorXd& step);
  void Save();
  void Restore();
  void Record(int iteration, double cost, bool accepted, Clock::time_point start);
  // One step from the point just accepted with the last factorization (a chord step: the
  // gradient here, the damped Hessian of the point before), kept when it lowers `cost`. It costs
  // a linearization and a solve, no factorization, and takes up the last linear-convergence
  // step the function tolerance stopped short of.
  void ChordStep(double* cost);

  const OptimizerOptions* options_ = nullptr;
  OptimizerSummary* summary_ = nullptr;
  std::vector<FreeBlock> blocks_;
  std::vector<Residual> residuals_;
  BlockNormalEquations normal_;
  Eigen::VectorXd gradient_;
  std::vector<double> saved_;
  std::vector<double> residual_buffer_;
  std::vector<double> ambient_jacobians_;  // per parameter, row-major
  std::vector<double> tangent_jacobians_;  // per parameter, row-major
  std::vector<RowMajor> plus_jacobians_;   // per free block
};

Status LevenbergMarquardt::Minimizer::Setup(const FreeBlockStructure& structure,
                                            const std::vector<int>& block_order,
                                            GraphProblem* problem) {
  ceres::Problem& ceres_problem = *problem->problem();
  int offset = 0, backup = 0;
  for (size_t b = 0; b < structure.pointers.size(); ++b) {
    double* values = structure.pointers[b];
    FreeBlock block{values,
                    ceres_problem.ParameterBlockSize(values),
                    structure.tangent_sizes[b],
                    ceres_problem.GetManifold(values),
                    offset,
                    backup};
    offset += block.tangent_size;
    backup += block.ambient_size;
    blocks_.push_back(block);
  }
  saved_.resize(backup);
  plus_jacobians_.resize(blocks_.size());
  for (size_t b = 0; b < blocks_.size(); ++b) {
    plus_jacobians_[b] = RowMajor::Identity(blocks_[b].ambient_size, blocks_[b].tangent_size);
  }
  CAIRN_RETURN_IF_ERROR(normal_.Analyze(structure.tangent_sizes, structure.adjacency, block_order));
  gradient_ = Eigen::VectorXd::Zero(normal_.size());

  size_t max_residuals = 0, max_jacobian = 0;
  residuals_.resize(structure.residuals.size());
  for (size_t r = 0; r < structure.residuals.size(); ++r) {
    const ceres::ResidualBlockId id = structure.residuals[r];
    if (ceres_problem.GetLossFunctionForResidualBlock(id) != nullptr)
      return Status::InvalidArgument("cairn's minimizer takes no robust loss");
    Residual& residual = residuals_[r];
    residual.cost = ceres_problem.GetCostFunctionForResidualBlock(id);
    ceres_problem.GetParameterBlocksForResidualBlock(id, &residual.parameters);
    residual.free_blocks = structure.residual_blocks[r];
    const int m = residual.cost->num_residuals();
    max_residuals = std::max<size_t>(max_residuals, m);
    size_t jacobian = 0;
    for (size_t p = 0; p < residual.parameters.size(); ++p) {
      jacobian += static_cast<size_t>(m) * residual.cost->parameter_block_sizes()[p];
    }
    max_jacobian = std::max(max_jacobian, jacobian);
    for (int a : residual.free_blocks) {
      for (int b : residual.free_blocks) {
        if (a < 0 || b < 0 || a < b) continue;
        const int slot = normal_.Slot(a, b);
        if (slot < 0) return Status::Internal("normal equations: a pair outside the pattern");
        residual.pair_slots.push_back(slot);
      }
    }
  }
  residual_buffer_.resize(max_residuals);
  ambient_jacobians_.resize(max_jacobian);
  tangent_jacobians_.resize(max_jacobian);
  return Status::Ok();
}

bool LevenbergMarquardt::Minimizer::Evaluate(bool linearize, double* cost) {
  if (linearize) {
    for (size_t b = 0; b < blocks_.size(); ++b) {
      const FreeBlock& block = blocks_[b];
      if (block.manifold != nullptr &&
          !block.manifold->PlusJacobian(block.values, plus_jacobians_[b].data())) {
        return false;
      }
    }
    normal_.SetZero();
    gradient_.setZero();
  }
  double sum = 0.0;
  double* jacobian_pointers[kMaxFactorVertices];
  const double* tangent_pointers[kMaxFactorVertices];
  for (const Residual& residual : residuals_) {
    const int m = residual.cost->num_residuals();
    const int parameters = static_cast<int>(residual.parameters.size());
    if (parameters > kMaxFactorVertices) return false;  // the registry refuses such types
    double* ambient = ambient_jacobians_.data();
    for (int p = 0; p < parameters; ++p) {
      const bool wanted = linearize && residual.free_blocks[p] >= 0;
      jacobian_pointers[p] = wanted ? ambient : nullptr;
      ambient += m * residual.cost->parameter_block_sizes()[p];
    }
    if (!residual.cost->Evaluate(residual.parameters.data(), residual_buffer_.data(),
                                 linearize ? jacobian_pointers : nullptr)) {
      return false;
    }
    const Eigen::Map<const Eigen::VectorXd> r(residual_buffer_.data(), m);
    if (!r.allFinite()) return false;
    sum += r.squaredNorm();
    if (!linearize) continue;
    double* tangent = tangent_jacobians_.data();
    for (int p = 0; p < parameters; ++p) {
      const int b = residual.free_blocks[p];
      tangent_pointers[p] = nullptr;
      if (b < 0) continue;
      const FreeBlock& block = blocks_[b];
      const Eigen::Map<const RowMajor> ja(jacobian_pointers[p], m, block.ambient_size);
      Eigen::Map<RowMajor> jt(tangent, m, block.tangent_size);
      jt.noalias() = ja * plus_jacobians_[b];
      if (!jt.allFinite()) return false;
      gradient_.segment(block.offset, block.tangent_size).noalias() += jt.transpose() * r;
      tangent_pointers[p] = tangent;
      tangent += m * block.tangent_size;
    }
    int pair = 0;
    for (int a = 0; a < parameters; ++a) {
      for (int b = 0; b < parameters; ++b) {
        const int ba = residual.free_blocks[a], bb = residual.free_blocks[b];
        if (ba < 0 || bb < 0 || ba < bb) continue;
        normal_.AddBlock(residual.pair_slots[pair++], m, tangent_pointers[a], tangent_pointers[b]);
      }
    }
  }
  *cost = 0.5 * sum;
  return true;
}

void LevenbergMarquardt::Minimizer::Save() {
  for (const FreeBlock& block : blocks_) {
    std::copy(block.values, block.values + block.ambient_size, saved_.data() + block.backup_offset);
  }
}

void LevenbergMarquardt::Minimizer::Restore() {
  for (const FreeBlock& block : blocks_) {
    const double* saved = saved_.data() + block.backup_offset;
    std::copy(saved, saved + block.ambient_size, block.values);
  }
}

void LevenbergMarquardt::Minimizer::MoveBy(const Eigen::VectorXd& step) {
  for (const FreeBlock& block : blocks_) {
    const double* saved = saved_.data() + block.backup_offset;
    const double* delta = step.data() + block.offset;
    if (block.manifold == nullptr || !block.manifold->Plus(saved, delta, block.values)) {
      // Euclidean (a failing Plus leaves the point where it was: the cost decides).
      for (int k = 0; k < block.ambient_size; ++k) {
        block.values[k] = saved[k] + (block.manifold == nullptr ? delta[k] : 0.0);
      }
    }
  }
}

void LevenbergMarquardt::Minimizer::Record(int iteration, double cost, bool accepted,
                                           Clock::time_point start) {
  summary_->trace.push_back({iteration, 2.0 * cost, SecondsSince(start), accepted});
}

void LevenbergMarquardt::Minimizer::ChordStep(double* cost) {
  double linearized_cost = 0.0;
  if (!Evaluate(/*linearize=*/true, &linearized_cost)) return;  // the accepted point stands
  Eigen::VectorXd step;
  const Clock::time_point linear_start = Clock::now();
  const Status solved = normal_.Solve(-gradient_, &step);
  summary_->linear_solver_seconds += SecondsSince(linear_start);
  ++summary_->linear_solves;
  if (!solved.ok() || !step.allFinite()) return;  // the accepted point stands
  Save();
  MoveBy(step);
  double polished = 0.0;
  if (Evaluate(/*linearize=*/false, &polished) && polished < *cost) {
    *cost = polished;
  } else {
    Restore();
  }
}

Status LevenbergMarquardt::Minimizer::Run(const OptimizerOptions& options, Clock::time_point start,
                                          OptimizerSummary* summary) {
  options_ = &options;
  summary_ = summary;
  const Clock::time_point minimizer_start = Clock::now();
  double cost = 0.0;
  if (!Evaluate(/*linearize=*/true, &cost))
    return Status::Internal("cairn's minimizer: the initial cost or Jacobian is not finite");
  summary_->initial_objective = 2.0 * cost;
  Record(0, cost, true, start);
  double radius = options_->algorithm == OptimizerOptions::Algorithm::kGaussNewton
                      ? kMaxRadius
                      : options_->initial_trust_region_radius;
  double decrease_factor = 2.0;
  std::string termination = "NO_CONVERGENCE";
  bool done = gradient_.lpNorm<Eigen::Infinity>() <= options_->gradient_tolerance;
  if (done) termination = "CONVERGENCE";
  Eigen::VectorXd damping(normal_.size()), step, h_step;
  int iteration = 0;
  int invalid_steps = 0;  // in a row
  while (!done && iteration < options_->max_iterations) {
    ++iteration;
    for (int k = 0; k < normal_.size(); ++k) {
      damping[k] = std::clamp(normal_.Diagonal(k), kMinDiagonal, kMaxDiagonal) / radius;
    }
    const Clock::time_point linear_start = Clock::now();
    Status solved = normal_.Factorize(damping);
    if (solved.ok()) solved = normal_.Solve(-gradient_, &step);
    summary_->linear_solver_seconds += SecondsSince(linear_start);
    ++summary_->linear_solves;
    if (!solved.ok() && solved.code() != Status::Code::kFailedPrecondition) return solved;

    bool accepted = false;
    double candidate_cost = cost;
    // Ceres' invalid step: the linear solve failed (a candidate whose cost cannot be evaluated
    // is an ordinary rejected step).
    const bool valid = solved.ok() && step.allFinite();
    if (valid) {
      // m(0) - m(step) for m(s) = |r + J s|^2 / 2 = cost + g^T s + s^T J^T J s / 2.
      normal_.Multiply(step, &h_step);
      const double model_decrease = -(gradient_.dot(step) + 0.5 * step.dot(h_step));
      Save();
      double x_norm = 0.0;
      for (double v : saved_) x_norm += v * v;
      x_norm = std::sqrt(x_norm);
      if (step.norm() <= options_->parameter_tolerance * (x_norm + options_->parameter_tolerance)) {
        termination = "CONVERGENCE";
        Record(iteration, cost, false, start);
        break;
      }
      MoveBy(step);
      if (Evaluate(/*linearize=*/false, &candidate_cost) && model_decrease > 0.0) {
        const double decrease = cost - candidate_cost;
        const double relative = decrease / model_decrease;
        if (std::abs(decrease) <= options_->function_tolerance * cost) {
          // Converged; the candidate is kept when it is no worse, then polished.
          if (decrease < 0.0) Restore();
          if (decrease > 0.0) {
            cost = candidate_cost;
            ChordStep(&cost);
          }
          termination = "CONVERGENCE";
          Record(iteration, cost, decrease > 0.0, start);
          break;
        }
        accepted = relative > kMinRelativeDecrease;
        if (accepted) {
          const double shape = 2.0 * relative - 1.0;
          radius = std::min(kMaxRadius, radius / std::max(1.0 / 3.0, 1.0 - shape * shape * shape));
          decrease_factor = 2.0;
        }
      }
      if (!accepted) Restore();
    }
    // Ceres' rule: five invalid steps in a row end the solve as a failure.
    invalid_steps = valid ? 0 : invalid_steps + 1;
    if (invalid_steps >= kMaxInvalidSteps) {
      return Status::Internal("cairn's minimizer: " + std::to_string(kMaxInvalidSteps) +
                              " invalid steps in a row (" +
                              (solved.ok() ? "a non-finite step" : solved.message()) + ")");
    }
    if (accepted) {
      cost = candidate_cost;
      if (!Evaluate(/*linearize=*/true, &cost))
        return Status::Internal("cairn's minimizer: a Jacobian is not finite");
      if (gradient_.lpNorm<Eigen::Infinity>() <= options_->gradient_tolerance) {
        termination = "CONVERGENCE";
        done = true;
      }
    } else {
      radius /= decrease_factor;
      decrease_factor *= 2.0;
      if (radius < kMinRadius) {
        termination = "CONVERGENCE";  // Ceres' "minimum trust region radius reached"
        done = true;
      }
    }
    Record(iteration, cost, accepted, start);
  }
  summary_->iterations = iteration;
  summary_->final_objective = 2.0 * cost;
  summary_->termination = termination;
  summary_->converged = termination == "CONVERGENCE";
  summary_->minimizer_seconds = SecondsSince(minimizer_start);
  return Status::Ok();
}

LevenbergMarquardt::LevenbergMarquardt() : minimizer_(std::make_unique<Minimizer>()) {}
LevenbergMarquardt::~LevenbergMarquardt() = default;

Status LevenbergMarquardt::Setup(const FreeBlockStructure& structure,
                                 const std::vector<int>& block_order, GraphProblem* problem) {
  if (set_up_) return Status::FailedPrecondition("cairn's minimizer: Setup twice");
  CAIRN_RETURN_IF_ERROR(minimizer_->Setup(structure, block_order, problem));
  set_up_ = true;
  return Status::Ok();
}

Status LevenbergMarquardt::Run(const OptimizerOptions& options, OptimizerSummary* summary) {
  if (!set_up_) return Status::FailedPrecondition("cairn's minimizer: Run before Setup");
  const Clock::time_point start = Clock::now();
  const Status status = minimizer_->Run(options, start, summary);
  summary->solve_seconds = SecondsSince(start);
  return status;
}

Status MinimizeLevenbergMarquardt(const OptimizerOptions& options,
                                  const FreeBlockStructure& structure,
                                  const std::vector<int>& block_order, GraphProblem* problem,
                                  OptimizerSummary* summary) {
  const Clock::time_point start = Clock::now();
  LevenbergMarquardt minimizer;
  CAIRN_RETURN_IF_ERROR(minimizer.Setup(structure, block_order, problem));
  summary->preprocessor_seconds = SecondsSince(start);
  const Status status = minimizer.Run(options, summary);
  summary->solve_seconds = SecondsSince(start);
  return status;
}

}  // namespace cairn::internal
