#include "cairn/solvers/sparse_cholesky.h"

#include <algorithm>
#include <cmath>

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
  permutation_.assign(n, 0);
  for (int i = 0; i < n; ++i) permutation_[i] = llt_.permutationP().indices()(i);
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
