#ifndef CAIRN_SOLVERS_SRC_FACTOR_LINEARIZATION_H_
#define CAIRN_SOLVERS_SRC_FACTOR_LINEARIZATION_H_

#include <vector>

#include <ceres/cost_function.h>
#include <ceres/loss_function.h>
#include <ceres/manifold.h>
#include <Eigen/Core>

#include "cairn/core/status.h"

namespace cairn::internal {

using RowMajorMatrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

// One factor's whitened residual r and tangent-space Jacobian J = dr/d(delta) at the given
// vertex values (x + delta on each vertex's manifold, delta = 0).
struct FactorLinearization {
  RowMajorMatrix jacobian;  // residuals x (the free vertices' tangent sizes, in vertex order)
  Eigen::VectorXd residual;
  double objective = 0.0;  // the factor's term of the objective there: |r|^2, rho(|r|^2) robust
};

// The vertices of one factor: each one's ambient values, manifold (null: Euclidean) and the
// tangent scalars it has in the system (0: held constant, no Jacobian columns).
struct FactorVertices {
  std::vector<const double*> values;
  std::vector<const ceres::Manifold*> manifolds;
  std::vector<int> tangent_sizes;
};

// Evaluates `cost` (whitened by its factor type) at `vertices`. With `loss`, r and J are scaled
// by sqrt(rho'(|r|^2)): the iteratively reweighted least-squares weight of a robust kernel.
// Internal when the cost fails or gives a value that is not finite.
Status LinearizeFactor(const ceres::CostFunction& cost, const ceres::LossFunction* loss,
                       const FactorVertices& vertices, FactorLinearization* out);

// |r|^2 of `cost` at the ambient values, without Jacobians or weight.
Status FactorChi2(const ceres::CostFunction& cost, const std::vector<const double*>& values,
                  double* chi2);

}  // namespace cairn::internal

#endif  // CAIRN_SOLVERS_SRC_FACTOR_LINEARIZATION_H_
