#include "cairn/solvers/covariance.h"

#include <cmath>
#include <unordered_set>
#include <utility>

#include <Eigen/Cholesky>
#include <ceres/covariance.h>

#include "cairn/solvers/graph_problem.h"

namespace cairn {
namespace {

// Ceres' quaternion tangent d is half a rotation vector (q (+) d = [sin|d| d/|d|, cos|d|] q,
// a rotation by 2|d|); SE2's tangent is already [dx dy dtheta].
Eigen::MatrixXd TangentToWorldPerturbation(VertexKind kind) {
  Eigen::VectorXd scale = Eigen::VectorXd::Ones(kind == VertexKind::kSE2 ? 3 : 6);
  if (kind == VertexKind::kSE3) scale.tail<3>().setConstant(2.0);
  return scale.asDiagonal();
}

}  // namespace

Status ComputeMarginalCovariances(const PoseGraph& graph, const std::vector<VertexId>& ids,
                                  std::vector<VertexCovariance>* out) {
  if (graph.factors().empty()) return Status::FailedPrecondition("covariances: the graph has no factors");
  internal::GraphProblem problem(graph);
  OptimizerSummary gauge;
  CAIRN_RETURN_IF_ERROR(problem.Build(/*robust=*/true, &gauge));
  ceres::Problem& ceres_problem = *problem.problem();

  std::vector<int> indices;
  std::vector<VertexKind> kinds(graph.vertices().size(), VertexKind::kSE2);
  if (ids.empty()) {
    for (size_t i = 0; i < graph.vertices().size(); ++i) {
      if (ceres_problem.HasParameterBlock(problem.Block(static_cast<int>(i))) &&
          PoseKindOfTag(graph.vertices()[i].tag, &kinds[i])) {
        indices.push_back(static_cast<int>(i));
      }
    }
  } else {
    for (VertexId id : ids) {
      const int index = graph.VertexIndex(id);
      if (index < 0) return Status::InvalidArgument("covariances: no vertex " + std::to_string(id));
      CAIRN_RETURN_IF_ERROR(PoseKindOf(graph.vertices()[index], "covariance", &kinds[index]));
      if (!ceres_problem.HasParameterBlock(problem.Block(index))) {
        return Status::InvalidArgument("covariances: vertex " + std::to_string(id) + " is in no factor");
      }
      indices.push_back(index);
    }
  }
  std::vector<std::pair<const double*, const double*>> pairs;
  std::unordered_set<const double*> requested;
  for (int index : indices) {
    const double* block = problem.Block(index);
    if (!ceres_problem.IsParameterBlockConstant(block) && requested.insert(block).second) {
      pairs.emplace_back(block, block);
    }
  }

  ceres::Covariance::Options options;
  options.algorithm_type = ceres::SPARSE_QR;
  options.sparse_linear_algebra_library_type = ceres::SUITE_SPARSE;
  ceres::Covariance covariance(options);
  if (!pairs.empty() && !covariance.Compute(pairs, &ceres_problem)) {
    return Status::FailedPrecondition(
        "covariances: the problem is rank deficient (a direction no factor or gauge constrains, "
        "e.g. a rotation about too few position priors), so (J^T J)^-1 does not exist");
  }

  std::vector<VertexCovariance> result;
  for (int index : indices) {
    const Vertex& vertex = graph.vertices()[index];
    const double* block = problem.Block(index);
    VertexCovariance entry;
    entry.id = vertex.id;
    entry.kind = kinds[index];
    const int size = TangentSize(entry.kind);
    entry.covariance = Eigen::MatrixXd::Zero(size, size);
    if (ceres_problem.IsParameterBlockConstant(block)) {
      entry.gauge = true;
      result.push_back(std::move(entry));
      continue;
    }
    const int tangent = ceres_problem.ParameterBlockTangentSize(block);
    Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> tangent_covariance(tangent, tangent);
    if (!covariance.GetCovarianceBlockInTangentSpace(block, block, tangent_covariance.data())) {
      return Status::Internal("covariances: Ceres has no block for vertex " + std::to_string(vertex.id));
    }
    if (tangent == size) {
      const Eigen::MatrixXd jacobian = TangentToWorldPerturbation(entry.kind);
      entry.covariance = jacobian * tangent_covariance * jacobian.transpose();
    } else {
      // Rotation held by the gauge (graph_problem.h): the tangent is the position alone, and
      // ambient position coordinates are the world-frame translation.
      entry.covariance.topLeftCorner(tangent, tangent) = tangent_covariance;
    }
    entry.covariance = (0.5 * (entry.covariance + entry.covariance.transpose())).eval();
    result.push_back(std::move(entry));
  }
  *out = std::move(result);
  return Status::Ok();
}

Status MahalanobisSquared(const VertexCovariance& covariance, const Eigen::VectorXd& error, double* distance) {
  const Eigen::Index size = covariance.covariance.rows();
  if (error.size() != size) {
    return Status::InvalidArgument("Mahalanobis distance: error of size " + std::to_string(error.size()) +
                                   " for a " + std::to_string(size) + " x " + std::to_string(size) + " covariance");
  }
  if (!error.allFinite() || !covariance.covariance.allFinite()) {
    return Status::InvalidArgument("Mahalanobis distance: non-finite value");
  }
  std::vector<Eigen::Index> free;
  for (Eigen::Index i = 0; i < size; ++i) {
    if (covariance.covariance(i, i) > 0.0) free.push_back(i);
  }
  Eigen::MatrixXd sub(free.size(), free.size());
  Eigen::VectorXd sub_error(free.size());
  for (size_t i = 0; i < free.size(); ++i) {
    sub_error[i] = error[free[i]];
    for (size_t j = 0; j < free.size(); ++j) sub(i, j) = covariance.covariance(free[i], free[j]);
  }
  const Eigen::LLT<Eigen::MatrixXd> llt(sub);
  if (llt.info() != Eigen::Success) return Status::InvalidArgument("Mahalanobis distance: covariance not positive definite");
  *distance = free.empty() ? 0.0 : sub_error.dot(llt.solve(sub_error));
  return Status::Ok();
}

}  // namespace cairn
