#include "coarse_edge_solver.h"

#include <string>
#include <vector>

#include <Eigen/Cholesky>
#include <Eigen/LU>

#include "cairn/core/information.h"
#include "cairn/core/pose.h"
#include "cairn/factors/pose_prior.h"
#include "cairn/factors/relative_pose_se2.h"
#include "cairn/factors/relative_pose_se3.h"

namespace cairn {
namespace internal {
namespace {

// Turns the marginal covariance (world-frame tangent perturbation of the measured pose, the
// block `block` of `*factor`'s cost) into the factor's information in its error coordinates:
// error e(x (+) d) ~ J d at the measurement, so Sigma_e = J Sigma J^T and information = its
// inverse. Sets factor->information and makes *cost.
Status FinishFactor(const FactorRegistry& registry, VertexKind kind,
                    const Eigen::MatrixXd& covariance, const std::vector<const double*>& poses,
                    int block, Factor* factor, std::unique_ptr<ceres::CostFunction>* cost) {
  const FactorType* type = registry.Find(factor->tag);
  if (type == nullptr) return Status::FailedPrecondition("registry has no " + factor->tag);
  const int t = TangentSize(kind);
  factor->information = Eigen::MatrixXd::Identity(t, t);
  std::unique_ptr<ceres::CostFunction> unit = type->make_cost(*factor);
  Eigen::MatrixXd jacobian;
  Eigen::VectorXd residual;
  CAIRN_RETURN_IF_ERROR(TangentJacobian(kind, *unit, poses, block, &jacobian, &residual));
  const Eigen::MatrixXd error_covariance = jacobian * covariance * jacobian.transpose();
  Eigen::LLT<Eigen::MatrixXd> llt(0.5 * (error_covariance + error_covariance.transpose()));
  if (llt.info() != Eigen::Success) {
    return Status::FailedPrecondition("coarse covariance is not positive definite");
  }
  Eigen::MatrixXd information = llt.solve(Eigen::MatrixXd::Identity(t, t));
  information = 0.5 * (information + information.transpose());
  if (!information.allFinite())
    return Status::FailedPrecondition("coarse information is not finite");
  // Rounding can leave an eigenvalue of an ill-conditioned inverse at -1e-7: project to the
  // nearest positive-definite matrix (as --repair_information does), so every coarse factor is
  // one PoseGraph::AddFactor accepts.
  RepairInformation(&information);
  CAIRN_RETURN_IF_ERROR(ValidateInformation(information, t).WithPrefix("coarse information"));
  factor->information = information;
  *cost = type->make_cost(*factor);
  return Status::Ok();
}

}  // namespace

Status SolveCoarseEdge(LocalProblem* problem, int from, int to, VertexId from_id, VertexId to_id,
                       int iterations, const FactorRegistry& registry, Factor* edge,
                       std::unique_ptr<ceres::CostFunction>* cost) {
  problem->held.assign(problem->poses.size(), 0);
  problem->held[from] = 1;
  GaussNewtonResult result;
  Eigen::MatrixXd covariance;
  CAIRN_RETURN_IF_ERROR(
      GaussNewtonWithMarginal(*problem, iterations, 1e-12, to, &result, &covariance));
  Factor factor;
  factor.vertices = {from_id, to_id};
  if (problem->kind == VertexKind::kSE2) {
    factor.tag = kRelativePoseSE2Tag;
    factor.measurement.resize(3);
    SE2::FromArray(problem->poses[from])
        .Between(SE2::FromArray(problem->poses[to]))
        .ToArray(factor.measurement.data());
  } else {
    factor.tag = kRelativePoseSE3Tag;
    factor.measurement.resize(7);
    SE3::FromArray(problem->poses[from])
        .Between(SE3::FromArray(problem->poses[to]))
        .ToArray(factor.measurement.data());
  }
  CAIRN_RETURN_IF_ERROR(FinishFactor(registry, problem->kind, covariance,
                                     {problem->poses[from], problem->poses[to]}, 1, &factor, cost));
  *edge = std::move(factor);
  return Status::Ok();
}

Status SolveCoarsePrior(LocalProblem* problem, int representative, VertexId representative_id,
                        int iterations, const FactorRegistry& registry, Factor* prior,
                        std::unique_ptr<ceres::CostFunction>* cost) {
  problem->held.assign(problem->poses.size(), 0);
  GaussNewtonResult result;
  Eigen::MatrixXd covariance;
  CAIRN_RETURN_IF_ERROR(
      GaussNewtonWithMarginal(*problem, iterations, 1e-12, representative, &result, &covariance));
  Factor factor;
  factor.vertices = {representative_id};
  const int a = AmbientSize(problem->kind);
  factor.tag = problem->kind == VertexKind::kSE2 ? kPosePriorSE2Tag : kPosePriorSE3Tag;
  factor.measurement.assign(problem->poses[representative], problem->poses[representative] + a);
  CAIRN_RETURN_IF_ERROR(FinishFactor(registry, problem->kind, covariance,
                                     {problem->poses[representative]}, 0, &factor, cost));
  *prior = std::move(factor);
  return Status::Ok();
}

}  // namespace internal
}  // namespace cairn
