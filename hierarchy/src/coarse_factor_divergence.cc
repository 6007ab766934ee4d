#include "coarse_factor_divergence.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <memory>
#include <string>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>

#include "cairn/factors/pose_prior.h"
#include "cairn/factors/relative_pose_se2.h"
#include "cairn/factors/relative_pose_se3.h"

namespace cairn {
namespace internal {

Status CoarseFactorDivergence(const FactorRegistry& registry, const Factor& current,
                              const Factor& replacement, double* divergence) {
  if (divergence == nullptr) return Status::InvalidArgument("CoarseFactorDivergence: no output");
  const std::string& tag = current.tag;
  const bool planar = tag == kRelativePoseSE2Tag || tag == kPosePriorSE2Tag;
  const bool spatial = tag == kRelativePoseSE3Tag || tag == kPosePriorSE3Tag;
  if (!planar && !spatial) return Status::InvalidArgument(tag + " is not a coarse factor's tag");
  const int ambient = planar ? 3 : 7;
  const int tangent = planar ? 3 : 6;
  const size_t arity = tag == kPosePriorSE2Tag || tag == kPosePriorSE3Tag ? 1 : 2;
  const auto well_formed = [&](const Factor& factor) {
    return factor.vertices.size() == arity &&
           static_cast<int>(factor.measurement.size()) == ambient &&
           factor.information.rows() == tangent && factor.information.cols() == tangent;
  };
  if (!well_formed(current)) return Status::InvalidArgument("a malformed " + tag + " factor");
  if (replacement.tag != tag || replacement.vertices != current.vertices ||
      replacement.robust.type != current.robust.type ||
      replacement.robust.width != current.robust.width) {
    *divergence = std::numeric_limits<double>::infinity();
    return Status::Ok();
  }
  if (!well_formed(replacement))
    return Status::InvalidArgument("a malformed replacement " + tag + " factor");
  const FactorType* type = registry.Find(tag);
  if (type == nullptr) return Status::FailedPrecondition("the registry has no " + tag);
  // Where `current` holds exactly: a prior's pose is its measurement; a relative pose from the
  // identity to the measurement.
  std::array<double, 7> first{}, second{};
  std::copy(current.measurement.begin(), current.measurement.end(), second.begin());
  if (!planar) first[6] = 1.0;
  const double* parameters[2] = {arity == 2 ? first.data() : second.data(), second.data()};
  const std::unique_ptr<ceres::CostFunction> cost = type->make_cost(replacement);
  if (cost == nullptr || cost->num_residuals() != tangent)
    return Status::Internal(tag + ": make_cost gave no cost of the error's size");
  Eigen::VectorXd error(cost->num_residuals());
  if (!cost->Evaluate(parameters, error.data(), nullptr) || !error.allFinite())
    return Status::InvalidArgument("the replacement " + tag + " factor does not evaluate");
  Eigen::LLT<Eigen::MatrixXd> llt(current.information);
  if (llt.info() != Eigen::Success)
    return Status::InvalidArgument("the current factor's information is not positive definite");
  // Eigenvalues of L^-1 replacement L^-T, current = L L^T: those of current^-1 replacement.
  const Eigen::MatrixXd inverse_factor =
      llt.matrixL().solve(Eigen::MatrixXd::Identity(tangent, tangent));
  const Eigen::MatrixXd ratio =
      inverse_factor * replacement.information * inverse_factor.transpose();
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eigen(0.5 * (ratio + ratio.transpose()),
                                                             Eigen::EigenvaluesOnly);
  double information_term = 0.0;
  for (int i = 0; i < tangent; ++i) {
    const double l = eigen.eigenvalues()[i];
    if (!(l > 0.0)) {
      *divergence = std::numeric_limits<double>::infinity();
      return Status::Ok();
    }
    information_term += l - 1.0 - std::log(l);
  }
  *divergence = 0.5 * (error.squaredNorm() + information_term);
  return Status::Ok();
}

}  // namespace internal
}  // namespace cairn
