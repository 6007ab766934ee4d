#ifndef CAIRN_SOLVERS_SRC_CYCLE_LAGRANGE_H_
#define CAIRN_SOLVERS_SRC_CYCLE_LAGRANGE_H_

#include <vector>

#include <Eigen/Core>
#include <Eigen/OrderingMethods>
#include <Eigen/SparseCholesky>
#include <Eigen/SparseCore>

#include "cairn/core/status.h"
#include "cairn/solvers/cycle_space_solver.h"
#include "cycle_problem.h"

namespace cairn {
namespace internal {

// The factorization of C H^-1 C^T (lower triangle, AMD ordering).
using ReducedLdlt =
    Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>, Eigen::Lower, Eigen::AMDOrdering<int>>;

// One linearization of the cycle problem for the Lagrange method: the priors' r_k, J_k^-1 and
// u_k = J_k^-1 r_k; the constraints' B = C J^-1 and the reduced right-hand side c - C u.
struct LagrangeLinearization {
  Eigen::VectorXd prior_residual;  // r_k
  std::vector<Small> j_inverse;
  Eigen::VectorXd unconstrained;                          // u_k = J_k^-1 r_k
  std::vector<std::vector<double>> constraint_jacobians;  // per constraint, its steps' B blocks
  Eigen::VectorXd constraint_error;                       // c_l - sum C_li u_k
  double constraint_l1 = 0.0;                             // ||c(x)||_1
};

// out_k += sum_l B_lk^T v_l, B stored per constraint as its steps' row-major d x d blocks.
void AddBTransposeTimes(CycleProblem& problem, const std::vector<std::vector<double>>& b_blocks,
                        const Eigen::VectorXd& v, std::vector<SmallVector>* out);

// (a) The paper's constrained Gauss-Newton (CycleSolverOptions::Method::kLagrange) on `problem`,
// in place. Fails (FailedPrecondition) when C H^-1 C^T would be too dense (see the options).
Status SolveLagrange(const CycleSolverOptions& options, CycleProblem* problem,
                     CycleSolverSummary* summary);

}  // namespace internal
}  // namespace cairn

#endif  // CAIRN_SOLVERS_SRC_CYCLE_LAGRANGE_H_
