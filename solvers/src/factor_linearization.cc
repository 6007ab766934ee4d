#include "factor_linearization.h"

#include <algorithm>
#include <cmath>

namespace cairn::internal {

Status LinearizeFactor(const ceres::CostFunction& cost, const ceres::LossFunction* loss,
                       const FactorVertices& vertices, FactorLinearization* out) {
  const int rows = cost.num_residuals();
  const std::vector<int32_t>& ambient_sizes = cost.parameter_block_sizes();
  const size_t count = vertices.values.size();
  int columns = 0;
  for (int t : vertices.tangent_sizes) columns += t;
  // Scratch kept between calls (a linearization per factor is the incremental path's inner
  // loop): their allocations cost about as much as the evaluation.
  thread_local std::vector<RowMajorMatrix> ambient;
  thread_local std::vector<double*> jacobians;
  thread_local RowMajorMatrix plus;
  if (ambient.size() < count) ambient.resize(count);
  jacobians.assign(count, nullptr);
  for (size_t v = 0; v < count; ++v) {
    if (vertices.tangent_sizes[v] == 0) continue;
    ambient[v].resize(rows, ambient_sizes[v]);
    jacobians[v] = ambient[v].data();
  }
  out->residual.resize(rows);
  if (!cost.Evaluate(vertices.values.data(), out->residual.data(), jacobians.data()))
    return Status::Internal("evaluating the factor's residual and Jacobian failed");
  out->jacobian.resize(rows, columns);
  int column = 0;
  for (size_t v = 0; v < count; ++v) {
    const int tangent = vertices.tangent_sizes[v];
    if (tangent == 0) continue;
    const ceres::Manifold* manifold = vertices.manifolds[v];
    if (manifold == nullptr) {
      out->jacobian.middleCols(column, tangent) = ambient[v];
    } else {
      plus.resize(manifold->AmbientSize(), manifold->TangentSize());
      if (!manifold->PlusJacobian(vertices.values[v], plus.data()))
        return Status::Internal("the vertex manifold's PlusJacobian failed");
      out->jacobian.middleCols(column, tangent) = ambient[v] * plus;
    }
    column += tangent;
  }
  const double chi2 = out->residual.squaredNorm();
  if (!std::isfinite(chi2) || !out->jacobian.allFinite())
    return Status::Internal("the factor's residual or Jacobian is not finite");
  out->objective = chi2;
  if (loss != nullptr) {
    double rho[3];
    loss->Evaluate(chi2, rho);
    const double scale = std::sqrt(std::max(0.0, rho[1]));
    out->residual *= scale;
    out->jacobian *= scale;
    out->objective = rho[0];
  }
  return Status::Ok();
}

Status FactorChi2(const ceres::CostFunction& cost, const std::vector<const double*>& values,
                  double* chi2) {
  Eigen::VectorXd residual(cost.num_residuals());
  if (!cost.Evaluate(values.data(), residual.data(), nullptr))
    return Status::Internal("evaluating the factor's residual failed");
  *chi2 = residual.squaredNorm();
  if (!std::isfinite(*chi2)) return Status::Internal("the factor's residual is not finite");
  return Status::Ok();
}

}  // namespace cairn::internal
