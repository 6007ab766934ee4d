#ifndef CAIRN_SOLVERS_CHOLMOD_SOLVER_H_
#define CAIRN_SOLVERS_CHOLMOD_SOLVER_H_

#include <memory>
#include <vector>

#include <Eigen/Core>
#include <Eigen/SparseCore>

#include "cairn/core/status.h"

namespace cairn {
namespace internal {

// A CHOLMOD Cholesky factorization (simplicial or supernodal, cholmod_view.h's rule) of a sparse
// symmetric positive-definite matrix in a given elimination order (e.g. a vertex order from
// ChooseEliminationOrder expanded to its scalars), and solves with it. The fast path for large
// linear least-squares systems (the chordal initialization's two systems share one analysis).
class CholmodSolver {
 public:
  CholmodSolver();
  ~CholmodSolver();  // not copyable: it owns a CHOLMOD factor

  // Factorizes `matrix` (square; only its lower triangle is read) in `order` (order[k]: the
  // column eliminated k-th, a permutation of 0..n-1). FailedPrecondition when the matrix is
  // not positive definite, InvalidArgument on a bad order. A matrix with the previous call's
  // lower-triangle pattern and order reuses its symbolic analysis.
  Status Factorize(const Eigen::SparseMatrix<double>& matrix, const std::vector<int>& order);
  // log det A = 2 sum log diag(L) of the last factorization (0 before any).
  double LogDeterminant() const;
  // X = A^-1 B, one column per right-hand side.
  Status Solve(const Eigen::MatrixXd& b, Eigen::MatrixXd* x) const;
  // How many symbolic analyses Factorize has run (for tests of the reuse).
  int analyses() const;

 private:
  struct State;
  std::unique_ptr<State> state_;
};

// The scalar order of a block order: block k's `block_size` scalars in place of block k
// (scalars numbered block * block_size + r).
std::vector<int> ExpandBlockOrder(const std::vector<int>& block_order, int block_size);

}  // namespace internal
}  // namespace cairn

#endif  // CAIRN_SOLVERS_CHOLMOD_SOLVER_H_
