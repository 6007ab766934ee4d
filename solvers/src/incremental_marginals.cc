// Questions the incremental optimizer's factorization answers: marginal covariances and a
// candidate factor's distance from the map.
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Cholesky>

#include "cairn/solvers/graph_problem.h"
#include "incremental_state.h"

namespace cairn::internal {

Status IncrementalState::CheckFactorized(const std::string& what) const {
  if (needs_refresh_ || !pending_factors_.empty() || !removed_factors_.empty() ||
      !cholesky_.factorized()) {
    return Status::FailedPrecondition(what + ": changes are not updated yet (call Update)");
  }
  return Status::Ok();
}

Status IncrementalState::SystemCovariance(const std::vector<int>& indices,
                                          Eigen::MatrixXd* covariance) const {
  std::vector<int> scalars;
  for (int index : indices) {
    const IncrementalVariable& variable = variables_[index];
    for (int k = 0; variable.offset >= 0 && k < variable.tangent; ++k)
      scalars.push_back(variable.offset + k);
  }
  CAIRN_RETURN_IF_ERROR(cholesky_.InverseBlock(scalars, covariance));
  *covariance = (0.5 * (*covariance + covariance->transpose())).eval();
  return Status::Ok();
}

Status IncrementalState::MarginalCovariance(const std::vector<VertexId>& ids,
                                            Eigen::MatrixXd* covariance) const {
  std::vector<int> indices;
  for (VertexId id : ids) {
    const int index = graph_.VertexIndex(id);
    if (index < 0) return Status::NotFound("no vertex " + std::to_string(id));
    for (int other : indices) {
      if (other == index)
        return Status::InvalidArgument("marginal covariance: vertex " + std::to_string(id) +
                                       " listed twice");
    }
    indices.push_back(index);
  }
  CAIRN_RETURN_IF_ERROR(CheckFactorized("marginal covariance"));
  std::vector<int> sizes;
  for (int index : indices) {
    const IncrementalVariable& variable = variables_[index];
    const VertexId id = graph_.vertices()[index].id;
    if (variable.rotation_held)
      return Status::FailedPrecondition("vertex " + std::to_string(id) +
                                        ": its rotation is held for the gauge");
    if (variable.offset < 0 && variable.factors.empty() && !variable.held)
      return Status::FailedPrecondition("vertex " + std::to_string(id) +
                                        " has no factor: its covariance is unbounded");
    sizes.push_back(graph_.VariableTypeOf(graph_.vertices()[index]).tangent_size);
  }
  Eigen::MatrixXd in_system;
  CAIRN_RETURN_IF_ERROR(SystemCovariance(indices, &in_system));
  // A vertex in the system has all its tangent there; held ones (FIX'd, the gauge) are zero.
  std::vector<int> at;  // each system scalar's row in `covariance`
  int row = 0;
  for (size_t i = 0; i < indices.size(); ++i) {
    for (int k = 0; variables_[indices[i]].offset >= 0 && k < sizes[i]; ++k) at.push_back(row + k);
    row += sizes[i];
  }
  covariance->setZero(row, row);
  for (size_t a = 0; a < at.size(); ++a) {
    for (size_t b = 0; b < at.size(); ++b) (*covariance)(at[a], at[b]) = in_system(a, b);
  }
  // Ceres' quaternion tangent is half a rotation vector: SE3 rotations to radians.
  Eigen::VectorXd scale = Eigen::VectorXd::Ones(row);
  row = 0;
  for (size_t i = 0; i < indices.size(); ++i) {
    if (IsPoseOfKind(graph_.vertices()[indices[i]], VertexKind::kSE3))
      scale.segment(row + 3, 3).setConstant(2.0);
    row += sizes[i];
  }
  *covariance = scale.asDiagonal() * (*covariance) * scale.asDiagonal();
  return Status::Ok();
}

int IncrementalState::ComponentOf(int index) const {
  while (parent_[index] != index) index = parent_[index];
  return index;
}

Status IncrementalState::GateDistance(const Factor& candidate, double* distance) const {
  Factor factor = candidate;
  CAIRN_RETURN_IF_ERROR(graph_.CheckFactor(&factor).WithPrefix("gate distance"));
  CAIRN_RETURN_IF_ERROR(CheckFactorized("gate distance"));
  const FactorType& type = *registry_->Find(factor.tag);
  const std::unique_ptr<ceres::CostFunction> cost = type.make_cost(factor);
  if (cost == nullptr)
    return Status::Internal(factor.tag + ": make_cost returned no cost function");
  CAIRN_RETURN_IF_ERROR(CheckCostShape(*registry_, type, *cost));
  std::vector<int> indices;
  for (VertexId id : factor.vertices) indices.push_back(graph_.VertexIndex(id));
  // Between components nothing else relates the vertices: the map cannot judge the factor.
  for (int index : indices) {
    if (ComponentOf(index) != ComponentOf(indices[0])) {
      *distance = 0.0;
      return Status::Ok();
    }
  }
  // Linearized at the current estimates in the system's tangent (a held vertex: no columns;
  // a gauge vertex with its rotation held: its translation's), as C is.
  Eigen::MatrixXd covariance;
  CAIRN_RETURN_IF_ERROR(SystemCovariance(indices, &covariance));
  std::vector<Point> points(indices.size());
  FactorVertices vertices;
  for (size_t i = 0; i < indices.size(); ++i) {
    const IncrementalVariable& variable = variables_[indices[i]];
    CAIRN_RETURN_IF_ERROR(Estimate(indices[i], points[i].data()));
    vertices.values.push_back(points[i].data());
    vertices.manifolds.push_back(variable.manifold);
    vertices.tangent_sizes.push_back(variable.offset >= 0 ? variable.tangent : 0);
  }
  FactorLinearization linearization;
  CAIRN_RETURN_IF_ERROR(LinearizeFactor(*cost, /*loss=*/nullptr, vertices, &linearization)
                            .WithPrefix("gate distance: " + factor.tag));
  const RowMajorMatrix& jacobian = linearization.jacobian;
  const Eigen::Index size = linearization.residual.size();
  const Eigen::MatrixXd innovation =
      Eigen::MatrixXd::Identity(size, size) + jacobian * covariance * jacobian.transpose();
  const Eigen::LLT<Eigen::MatrixXd> llt(innovation);
  if (llt.info() != Eigen::Success)
    return Status::Internal("gate distance: the innovation covariance is not positive definite");
  *distance = linearization.residual.dot(llt.solve(linearization.residual));
  return Status::Ok();
}

}  // namespace cairn::internal
