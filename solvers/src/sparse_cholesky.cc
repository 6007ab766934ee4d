#include "cairn/solvers/sparse_cholesky.h"

#include <algorithm>
#include <cmath>
#include <string>

namespace cairn {
namespace internal {

Status SparseCholesky::Factorize(const Eigen::SparseMatrix<double>& matrix) {
  if (matrix.rows() != matrix.cols() || matrix.rows() == 0) {
    return Status::InvalidArgument("sparse Cholesky needs a non-empty square matrix");
  }
  llt_.compute(matrix);
  if (llt_.info() != Eigen::Success) {
    return Status::FailedPrecondition("matrix is not positive definite (sparse Cholesky failed)");
  }
  factor_ = llt_.matrixL().nestedExpression();
  const int n = size();
  permutation_.assign(n, 0);
  for (int i = 0; i < n; ++i) permutation_[i] = llt_.permutationP().indices()(i);
  return Finish();
}

Status SparseCholesky::Factorize(const Eigen::SparseMatrix<double>& matrix,
                                 const std::vector<int>& order) {
  const int n = static_cast<int>(matrix.rows());
  if (matrix.cols() != n || n == 0) {
    return Status::InvalidArgument("sparse Cholesky needs a non-empty square matrix");
  }
  if (static_cast<int>(order.size()) != n) {
    return Status::InvalidArgument("sparse Cholesky: an order of " + std::to_string(order.size()) +
                                   " for " + std::to_string(n) + " rows");
  }
  Eigen::PermutationMatrix<Eigen::Dynamic, Eigen::Dynamic, int> p(n);
  std::vector<char> seen(n, 0);
  for (int k = 0; k < n; ++k) {
    if (order[k] < 0 || order[k] >= n || seen[order[k]]) {
      return Status::InvalidArgument("sparse Cholesky: the order is not a permutation");
    }
    seen[order[k]] = 1;
    p.indices()(order[k]) = k;  // row order[k] becomes row k
  }
  Eigen::SparseMatrix<double> permuted;
  permuted = matrix.twistedBy(p);  // P A P^T, both triangles
  given_order_llt_.compute(permuted);
  if (given_order_llt_.info() != Eigen::Success) {
    return Status::FailedPrecondition("matrix is not positive definite (sparse Cholesky failed)");
  }
  factor_ = given_order_llt_.matrixL().nestedExpression();
  permutation_.assign(p.indices().data(), p.indices().data() + n);
  return Finish();
}

Status SparseCholesky::Finish() {
  const int n = size();
  parent_.assign(n, -1);
  log_determinant_ = 0.0;
  for (int j = 0; j < n; ++j) {
    Eigen::SparseMatrix<double>::InnerIterator it(factor_, j);
    if (!it || it.row() != j || !(it.value() > 0.0)) {
      return Status::FailedPrecondition("matrix is not positive definite (zero pivot)");
    }
    log_determinant_ += 2.0 * std::log(it.value());
    ++it;
    if (it) parent_[j] = it.row();  // rows are sorted: the first below the diagonal
  }
  if (!std::isfinite(log_determinant_))
    return Status::FailedPrecondition("log-determinant is not finite");
  mark_.assign(n, 0);
  return Status::Ok();
}

void SparseCholesky::HalfSolve(const SparseVector& b, Eigen::VectorXd* y,
                               std::vector<int>* pattern) const {
  pattern->clear();
  // Reach of b's nonzeros in the elimination tree: the rows y can be nonzero in.
  for (const auto& [index, value] : b) {
    int j = permutation_[index];
    (*y)(j) += value;
    while (j >= 0 && !mark_[j]) {
      mark_[j] = 1;
      pattern->push_back(j);
      j = parent_[j];
    }
  }
  std::sort(pattern->begin(), pattern->end());
  for (int j : *pattern) {
    mark_[j] = 0;
    Eigen::SparseMatrix<double>::InnerIterator it(factor_, j);
    const double yj = (*y)(j) / it.value();
    (*y)(j) = yj;
    if (yj == 0.0) continue;
    for (++it; it; ++it) (*y)(it.row()) -= it.value() * yj;
  }
}

}  // namespace internal
}  // namespace cairn
