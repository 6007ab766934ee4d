#include "cairn/factors/particle_prior.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <memory>
#include <sstream>
#include <string>
#include <utility>

#include <ceres/cost_function.h>
#include <Eigen/Eigenvalues>

#include "cairn/core/information.h"
#include "cairn/factors/pose_prior.h"
#include "cairn/factors/position_prior.h"

namespace cairn {
namespace {

// Karcher iterations on the circle stop when the step is below this (radians) or after
// kMaxMeanIterations (a concentrated set converges in a few).
constexpr double kMeanStepTolerance = 1e-14;
constexpr int kMaxMeanIterations = 100;
// Mean resultant length |sum w e^(i theta)| / sum w below which headings have no mean, and the
// relative gap between the two largest eigenvalues of sum w q q^T below which rotations have none.
constexpr double kMinMeanResultant = 1e-9;
constexpr double kMinRotationEigenGap = 1e-9;

std::string ParticleLabel(size_t i) { return "particle " + std::to_string(i); }

// Normalized weights (sum 1) and what the covariance needs from them.
struct Weights {
  std::vector<double> normalized;
  double sum_of_squares = 0.0;  // sum of normalized^2 = 1 / effective sample size
  int positive = 0;
};

Status NormalizeWeights(const std::vector<double>& weights, int dim, Weights* out) {
  double largest = 0.0;
  for (size_t i = 0; i < weights.size(); ++i) {
    if (!std::isfinite(weights[i]) || weights[i] < 0.0) {
      std::ostringstream message;
      message << ParticleLabel(i) << ": weight " << weights[i] << " is negative or not finite";
      return Status::InvalidArgument(message.str());
    }
    largest = std::max(largest, weights[i]);
  }
  if (!(largest > 0.0)) {
    return Status::InvalidArgument("total particle weight is zero (" +
                                   std::to_string(weights.size()) + " particles)");
  }
  Weights result;
  result.normalized.resize(weights.size());
  double total = 0.0;
  for (size_t i = 0; i < weights.size(); ++i) {
    result.normalized[i] = weights[i] / largest;  // in [0, 1]: no overflow in the sums
    total += result.normalized[i];
    if (weights[i] > 0.0) ++result.positive;
  }
  for (double& w : result.normalized) {
    w /= total;
    result.sum_of_squares += w * w;
  }
  if (result.positive < dim + 1) {
    return Status::InvalidArgument(
        std::to_string(result.positive) + " particles with positive weight, a " +
        std::to_string(dim) + "-dimensional covariance needs at least " + std::to_string(dim + 1));
  }
  const double effective = 1.0 / result.sum_of_squares;
  if (effective < dim + 1) {
    std::ostringstream message;
    message << "effective sample size " << effective << " (sum w)^2 / sum w^2 is below " << dim + 1
            << ": the weight sits on too few particles for a " << dim << "-dimensional covariance";
    return Status::InvalidArgument(message.str());
  }
  *out = std::move(result);
  return Status::Ok();
}

// The errors of the particles about the mean, through the prior's own cost with identity
// information (residual = error), so the covariance is in exactly the factor's coordinates.
Eigen::VectorXd ErrorOf(const ceres::CostFunction& cost, const double* particle) {
  Eigen::VectorXd error(cost.num_residuals());
  const double* parameters[1] = {particle};
  cost.Evaluate(parameters, error.data(), nullptr);
  return error;
}

// C = sum w e e^T / (1 - sum w^2) and its inverse, or why not.
Status InformationFromErrors(const std::vector<Eigen::VectorXd>& errors, const Weights& weights,
                             const ParticlePriorOptions& options, Eigen::MatrixXd* information,
                             Eigen::MatrixXd* covariance) {
  const int dim = static_cast<int>(errors.front().size());
  Eigen::MatrixXd c = Eigen::MatrixXd::Zero(dim, dim);
  for (size_t i = 0; i < errors.size(); ++i) {
    if (weights.normalized[i] > 0.0)
      c.noalias() += weights.normalized[i] * errors[i] * errors[i].transpose();
  }
  c /= 1.0 - weights.sum_of_squares;  // > 0: the effective sample size is >= dim + 1 >= 2
  c = 0.5 * (c + c.transpose()).eval();
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eigen(c);
  const double smallest = eigen.eigenvalues().minCoeff();
  const double largest = eigen.eigenvalues().maxCoeff();
  if (!c.allFinite() || !(largest > 0.0) || !(smallest > options.min_eigenvalue_ratio * largest)) {
    std::ostringstream message;
    message << "the particles' covariance is singular or ill-conditioned (eigenvalues " << smallest
            << " to " << largest << ", ratio limit " << options.min_eigenvalue_ratio
            << "): the particles do not spread in every direction of the error";
    return Status::InvalidArgument(message.str());
  }
  const Eigen::MatrixXd inverse = eigen.eigenvectors() *
                                  eigen.eigenvalues().cwiseInverse().asDiagonal() *
                                  eigen.eigenvectors().transpose();
  Eigen::MatrixXd symmetric = 0.5 * (inverse + inverse.transpose());
  CAIRN_RETURN_IF_ERROR(ValidateInformation(symmetric, dim).WithPrefix("particle prior"));
  *information = std::move(symmetric);
  *covariance = std::move(c);
  return Status::Ok();
}

Status CheckFinite(const double* values, int size, size_t i) {
  for (int k = 0; k < size; ++k) {
    if (!std::isfinite(values[k]))
      return Status::InvalidArgument(ParticleLabel(i) + ": not finite");
  }
  return Status::Ok();
}

// Weighted arithmetic mean of the first `dim` entries of each state.
template <typename State>
Eigen::VectorXd WeightedMean(const std::vector<State>& states, const Weights& weights, int dim) {
  Eigen::VectorXd mean = Eigen::VectorXd::Zero(dim);
  for (size_t i = 0; i < states.size(); ++i) {
    mean += weights.normalized[i] * Eigen::Map<const Eigen::VectorXd>(states[i].data(), dim);
  }
  return mean;
}

// Fills `prior` and `report` from the particles' states (ambient arrays) and their mean.
template <typename State>
Status Finish(const char* tag, VertexId vertex, std::vector<double> measurement,
              std::unique_ptr<ceres::CostFunction> cost, const std::vector<State>& states,
              const Weights& weights, const ParticlePriorOptions& options, Factor* prior,
              ParticlePriorReport* report) {
  std::vector<Eigen::VectorXd> errors;
  errors.reserve(states.size());
  for (const State& state : states) errors.push_back(ErrorOf(*cost, state.data()));
  Factor factor;
  Eigen::MatrixXd covariance;
  CAIRN_RETURN_IF_ERROR(
      InformationFromErrors(errors, weights, options, &factor.information, &covariance));
  factor.tag = tag;
  factor.vertices = {vertex};
  factor.measurement = std::move(measurement);
  *prior = std::move(factor);
  if (report != nullptr) {
    report->used_particles = weights.positive;
    report->effective_sample_size = 1.0 / weights.sum_of_squares;
    report->covariance = std::move(covariance);
  }
  return Status::Ok();
}

template <typename Particle>
std::vector<double> WeightsOf(const std::vector<Particle>& particles) {
  std::vector<double> weights;
  weights.reserve(particles.size());
  for (const Particle& particle : particles) weights.push_back(particle.weight);
  return weights;
}

}  // namespace

Status ParticlePriorOptions::Validate() const {
  if (!(min_eigenvalue_ratio > 0.0 && min_eigenvalue_ratio < 1.0)) {
    return Status::InvalidArgument("min_eigenvalue_ratio must be in (0, 1)");
  }
  return Status::Ok();
}

Status PosePriorSE2FromParticles(const std::vector<WeightedPoseSE2>& particles, VertexId vertex,
                                 Factor* prior, const ParticlePriorOptions& options,
                                 ParticlePriorReport* report) {
  CAIRN_RETURN_IF_ERROR(options.Validate());
  std::vector<std::array<double, 3>> states(particles.size());
  for (size_t i = 0; i < particles.size(); ++i) {
    particles[i].pose.ToArray(states[i].data());
    CAIRN_RETURN_IF_ERROR(CheckFinite(states[i].data(), 3, i));
  }
  Weights weights;
  CAIRN_RETURN_IF_ERROR(NormalizeWeights(WeightsOf(particles), 3, &weights));
  const Eigen::VectorXd position = WeightedMean(states, weights, 2);
  double sum_sin = 0.0, sum_cos = 0.0;
  for (size_t i = 0; i < states.size(); ++i) {
    sum_sin += weights.normalized[i] * std::sin(states[i][2]);
    sum_cos += weights.normalized[i] * std::cos(states[i][2]);
  }
  if (std::hypot(sum_sin, sum_cos) < kMinMeanResultant) {
    return Status::InvalidArgument(
        "the particles' headings have no mean: they spread evenly "
        "around the circle (mean resultant length ~0)");
  }
  double heading = std::atan2(sum_sin, sum_cos);
  for (int iteration = 0; iteration < kMaxMeanIterations; ++iteration) {
    double step = 0.0;
    for (size_t i = 0; i < states.size(); ++i) {
      step += weights.normalized[i] * WrapAngle(states[i][2] - heading);
    }
    heading = WrapAngle(heading + step);
    if (std::abs(step) < kMeanStepTolerance) break;
  }
  const SE2 mean(position[0], position[1], heading);
  return Finish(kPosePriorSE2Tag, vertex, {mean.t.x(), mean.t.y(), mean.theta},
                MakePosePriorSE2Cost(mean, Eigen::Matrix3d::Identity()), states, weights, options,
                prior, report);
}

Status PosePriorSE3FromParticles(const std::vector<WeightedPoseSE3>& particles, VertexId vertex,
                                 Factor* prior, const ParticlePriorOptions& options,
                                 ParticlePriorReport* report) {
  CAIRN_RETURN_IF_ERROR(options.Validate());
  std::vector<std::array<double, 7>> states(particles.size());
  for (size_t i = 0; i < particles.size(); ++i) {
    particles[i].pose.ToArray(states[i].data());
    CAIRN_RETURN_IF_ERROR(CheckFinite(states[i].data(), 7, i));
    Eigen::Map<Eigen::Vector4d> q(states[i].data() + 3);
    const double norm = q.stableNorm();
    if (!(norm > 1e-12) || !std::isfinite(norm)) {
      return Status::InvalidArgument(ParticleLabel(i) + ": quaternion is zero or not normalizable");
    }
    q /= norm;
  }
  Weights weights;
  CAIRN_RETURN_IF_ERROR(NormalizeWeights(WeightsOf(particles), 6, &weights));
  const Eigen::VectorXd position = WeightedMean(states, weights, 3);
  // Markley's average: q q^T does not depend on q's sign.
  Eigen::Matrix4d scatter = Eigen::Matrix4d::Zero();
  for (size_t i = 0; i < states.size(); ++i) {
    const Eigen::Map<const Eigen::Vector4d> q(states[i].data() + 3);
    scatter.noalias() += weights.normalized[i] * q * q.transpose();
  }
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix4d> eigen(scatter);  // ascending eigenvalues
  if (eigen.eigenvalues()[3] - eigen.eigenvalues()[2] <
      kMinRotationEigenGap * eigen.eigenvalues()[3]) {
    return Status::InvalidArgument(
        "the particles' rotations have no unique mean (the two largest "
        "eigenvalues of sum w q q^T coincide)");
  }
  Eigen::Vector4d q_mean = eigen.eigenvectors().col(3).normalized();  // [x y z w]
  if (q_mean[3] < 0.0) q_mean = -q_mean;
  const SE3 mean(Eigen::Vector3d(position[0], position[1], position[2]),
                 Eigen::Quaterniond(q_mean[3], q_mean[0], q_mean[1], q_mean[2]));
  std::vector<double> measurement(7);
  mean.ToArray(measurement.data());
  return Finish(kPosePriorSE3Tag, vertex, std::move(measurement),
                MakePosePriorSE3Cost(mean, Eigen::Matrix<double, 6, 6>::Identity()), states,
                weights, options, prior, report);
}

Status PositionPriorSE2FromParticles(const std::vector<WeightedPosition2>& particles,
                                     VertexId vertex, Factor* prior,
                                     const ParticlePriorOptions& options,
                                     ParticlePriorReport* report) {
  CAIRN_RETURN_IF_ERROR(options.Validate());
  // As SE2 pose blocks [x y 0] (the cost's parameter block); the heading does not enter.
  std::vector<std::array<double, 3>> states(particles.size());
  for (size_t i = 0; i < particles.size(); ++i) {
    states[i] = {particles[i].position.x(), particles[i].position.y(), 0.0};
    CAIRN_RETURN_IF_ERROR(CheckFinite(states[i].data(), 2, i));
  }
  Weights weights;
  CAIRN_RETURN_IF_ERROR(NormalizeWeights(WeightsOf(particles), 2, &weights));
  const Eigen::Vector2d mean = WeightedMean(states, weights, 2);
  return Finish(kPositionPriorSE2Tag, vertex, {mean.x(), mean.y()},
                MakePositionPriorSE2Cost(mean, Eigen::Matrix2d::Identity()), states, weights,
                options, prior, report);
}

Status PositionPriorSE3FromParticles(const std::vector<WeightedPosition3>& particles,
                                     VertexId vertex, Factor* prior,
                                     const ParticlePriorOptions& options,
                                     ParticlePriorReport* report) {
  CAIRN_RETURN_IF_ERROR(options.Validate());
  // As SE3 pose blocks [x y z 0 0 0 1]; the rotation does not enter.
  std::vector<std::array<double, 7>> states(particles.size());
  for (size_t i = 0; i < particles.size(); ++i) {
    const Eigen::Vector3d& p = particles[i].position;
    states[i] = {p.x(), p.y(), p.z(), 0.0, 0.0, 0.0, 1.0};
    CAIRN_RETURN_IF_ERROR(CheckFinite(states[i].data(), 3, i));
  }
  Weights weights;
  CAIRN_RETURN_IF_ERROR(NormalizeWeights(WeightsOf(particles), 3, &weights));
  const Eigen::Vector3d mean = WeightedMean(states, weights, 3);
  return Finish(kPositionPriorSE3Tag, vertex, {mean.x(), mean.y(), mean.z()},
                MakePositionPriorSE3Cost(mean, Eigen::Matrix3d::Identity()), states, weights,
                options, prior, report);
}

}  // namespace cairn
