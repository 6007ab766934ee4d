// Questions the incremental optimizer's factorization answers: marginal covariances and
// candidate factors' distance from the map; and whether AddFactor would take a factor.
#include <algorithm>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>

#include "cairn/solvers/graph_problem.h"
#include "incremental_state.h"

namespace cairn::internal {

Status IncrementalState::CheckFactor(const Factor& candidate) const {
  Factor factor = candidate;
  CAIRN_RETURN_IF_ERROR(graph_.CheckFactor(&factor));
  const FactorType& type = *registry_->Find(factor.tag);
  const std::unique_ptr<ceres::CostFunction> cost = type.make_cost(factor);
  if (cost == nullptr)
    return Status::Internal(factor.tag + ": make_cost returned no cost function");
  return CheckCostShape(*registry_, type, *cost);
}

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
  if (ids.empty()) return Status::InvalidArgument("marginal covariance: no vertex listed");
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

bool IncrementalState::MapRelates(const std::vector<Factor>& candidates,
                                  const std::vector<int>& indices) const {
  // A vertex without factors: nothing else determines it (a FIX'd one is known exactly).
  for (int index : indices) {
    if (variables_[index].factors.empty() && !variables_[index].held) return false;
  }
  // Each component without FIX'd vertices or priors is expressed in its own gauge: the relative
  // pose of two such, or an absolute measurement in one, is not determined by the map.
  const auto stable = [&](int index) {
    const ComponentInfo& info = components_[ComponentOf(index)];
    return info.stable || info.has_fixed;  // a lone FIX'd vertex has no refresh's `stable`
  };
  for (int index : indices) {
    if (ComponentOf(index) != ComponentOf(indices[0]) && !(stable(index) && stable(indices[0])))
      return false;
  }
  for (const Factor& candidate : candidates) {
    if (registry_->Find(candidate.tag)->is_absolute &&
        !stable(graph_.VertexIndex(candidate.vertices[0])))
      return false;
  }
  return true;
}

Status IncrementalState::GateDistance(const std::vector<Factor>& candidates,
                                      GateResult* result) const {
  if (candidates.empty()) return Status::InvalidArgument("gate distance: no candidate");
  std::vector<std::unique_ptr<ceres::CostFunction>> costs;
  std::vector<int> indices;  // the candidates' vertices, distinct, in order of appearance
  std::vector<std::vector<int>> slots(candidates.size());  // each factor's vertices in `indices`
  for (size_t c = 0; c < candidates.size(); ++c) {
    Factor factor = candidates[c];
    CAIRN_RETURN_IF_ERROR(graph_.CheckFactor(&factor).WithPrefix("gate distance"));
    const FactorType& type = *registry_->Find(factor.tag);
    costs.push_back(type.make_cost(factor));
    if (costs.back() == nullptr)
      return Status::Internal(factor.tag + ": make_cost returned no cost function");
    CAIRN_RETURN_IF_ERROR(CheckCostShape(*registry_, type, *costs.back()));
    for (VertexId id : factor.vertices) {
      const int index = graph_.VertexIndex(id);
      const auto at = std::find(indices.begin(), indices.end(), index);
      slots[c].push_back(static_cast<int>(at - indices.begin()));
      if (at == indices.end()) indices.push_back(index);
    }
  }
  CAIRN_RETURN_IF_ERROR(CheckFactorized("gate distance"));
  if (!MapRelates(candidates, indices)) {
    *result = GateResult{0.0, std::numeric_limits<double>::infinity()};
    return Status::Ok();
  }
  // C over the vertices' system scalars; each factor linearized at the current estimates in
  // the system's tangent (a held vertex: no columns; a gauge vertex with its rotation held: its
  // translation's), its Jacobian placed at its vertices' columns of C.
  Eigen::MatrixXd covariance;
  CAIRN_RETURN_IF_ERROR(SystemCovariance(indices, &covariance));
  std::vector<int> column_of(indices.size());  // each vertex's first column in C
  std::vector<Point> points(indices.size());
  int columns = 0;
  for (size_t i = 0; i < indices.size(); ++i) {
    const IncrementalVariable& variable = variables_[indices[i]];
    column_of[i] = columns;
    columns += variable.offset >= 0 ? variable.tangent : 0;
    CAIRN_RETURN_IF_ERROR(Estimate(indices[i], points[i].data()));
  }
  std::vector<FactorLinearization> linearizations(candidates.size());
  Eigen::Index rows = 0;
  for (size_t c = 0; c < candidates.size(); ++c) {
    FactorVertices vertices;
    for (int slot : slots[c]) {
      const IncrementalVariable& variable = variables_[indices[slot]];
      vertices.values.push_back(points[slot].data());
      vertices.manifolds.push_back(variable.manifold);
      vertices.tangent_sizes.push_back(variable.offset >= 0 ? variable.tangent : 0);
    }
    CAIRN_RETURN_IF_ERROR(LinearizeFactor(*costs[c], /*loss=*/nullptr, vertices, &linearizations[c])
                              .WithPrefix("gate distance: " + candidates[c].tag));
    rows += linearizations[c].residual.size();
  }
  Eigen::MatrixXd jacobian = Eigen::MatrixXd::Zero(rows, columns);
  Eigen::VectorXd residual(rows);
  Eigen::Index row = 0;
  for (size_t c = 0; c < candidates.size(); ++c) {
    const FactorLinearization& linearization = linearizations[c];
    const Eigen::Index size = linearization.residual.size();
    residual.segment(row, size) = linearization.residual;
    int column = 0;
    for (int slot : slots[c]) {
      const IncrementalVariable& variable = variables_[indices[slot]];
      const int tangent = variable.offset >= 0 ? variable.tangent : 0;
      jacobian.block(row, column_of[slot], size, tangent) +=
          linearization.jacobian.middleCols(column, tangent);
      column += tangent;
    }
    row += size;
  }
  const Eigen::MatrixXd predicted = jacobian * covariance * jacobian.transpose();
  const Eigen::LLT<Eigen::MatrixXd> llt(Eigen::MatrixXd::Identity(rows, rows) + predicted);
  if (llt.info() != Eigen::Success)
    return Status::Internal("gate distance: the innovation covariance is not positive definite");
  result->distance = residual.dot(llt.solve(residual));
  result->leverage =
      Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(predicted, Eigen::EigenvaluesOnly)
          .eigenvalues()
          .maxCoeff();
  return Status::Ok();
}

}  // namespace cairn::internal
