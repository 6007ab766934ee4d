#ifndef CAIRN_SOLVERS_SPARSE_CHOLESKY_H_
#define CAIRN_SOLVERS_SPARSE_CHOLESKY_H_

#include <utility>
#include <vector>

#include <Eigen/SparseCholesky>
#include <Eigen/SparseCore>

#include "cairn/core/status.h"

namespace cairn {
namespace internal {

// Sparse Cholesky P A P^T = L L^T of a symmetric positive-definite matrix with Eigen's
// SimplicialLLT, in its AMD fill-reducing ordering or a given one (never dense). Besides the
// log-determinant, it offers half solves y = L^-1 P b for sparse b that touch only the
// elimination-tree paths from b's nonzeros to the root, so that b^T A^-1 b = |y|^2 and b^T A^-1 c =
// y_b . y_c: the building block of the rank-1 / low-rank updates (matrix determinant lemma,
// Woodbury) that reuse one factorization instead of refactorizing per candidate.
class SparseCholesky {
 public:
  // Fails (FailedPrecondition) when `matrix` is not positive definite.
  Status Factorize(const Eigen::SparseMatrix<double>& matrix);
  // The same in a given elimination order (order[k]: the row eliminated k-th, a permutation),
  // e.g. nested dissection, whose shallow elimination tree (depth log2 n on a chain, where AMD's
  // is n/2) keeps half solves short. InvalidArgument on a bad order.
  Status Factorize(const Eigen::SparseMatrix<double>& matrix, const std::vector<int>& order);

  int size() const { return static_cast<int>(factor_.rows()); }
  // Nonzeros of L.
  long long factor_nonzeros() const { return static_cast<long long>(factor_.nonZeros()); }
  // log det A = 2 sum log L_ii.
  double LogDeterminant() const { return log_determinant_; }

  // A sparse vector as (index, value) pairs in A's numbering.
  using SparseVector = std::vector<std::pair<int, double>>;
  // y = L^-1 P b. `y` is dense (size()), zero outside `pattern`, the rows it touched (sorted).
  // `y` must be all zero on entry (callers reuse one buffer and clear `pattern` entries).
  void HalfSolve(const SparseVector& b, Eigen::VectorXd* y, std::vector<int>* pattern) const;

 private:
  // From factor_ and permutation_: the elimination tree, the log-determinant, the checks.
  Status Finish();

  Eigen::SimplicialLLT<Eigen::SparseMatrix<double>, Eigen::Lower, Eigen::AMDOrdering<int>> llt_;
  Eigen::SimplicialLLT<Eigen::SparseMatrix<double>, Eigen::Lower, Eigen::NaturalOrdering<int>>
      given_order_llt_;                 // of P A P^T, P from the given order
  Eigen::SparseMatrix<double> factor_;  // L, column-major, diagonal first in each column
  std::vector<int> parent_;             // elimination tree of L
  std::vector<int> permutation_;        // P: b_i goes to row permutation_[i]
  double log_determinant_ = 0.0;
  mutable std::vector<char> mark_;
};

}  // namespace internal
}  // namespace cairn

#endif  // CAIRN_SOLVERS_SPARSE_CHOLESKY_H_
