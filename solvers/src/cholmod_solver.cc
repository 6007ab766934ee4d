#include "cairn/solvers/cholmod_solver.h"

#include <algorithm>
#include <cmath>
#include <string>

#include <cholmod.h>

#include "cholmod_view.h"

namespace cairn {
namespace internal {

struct CholmodSolver::State : CholmodFactor {
  int size = 0;
  // The pattern and order `factor`'s analysis is of.
  std::vector<int> column_starts, rows, order;
  int analyses = 0;
  void Reset() {
    Free();
    size = 0;
    column_starts.clear();
  }
  bool Analyzed(const Eigen::SparseMatrix<double>& lower, const std::vector<int>& given) const {
    const int n = static_cast<int>(lower.cols());
    return factor != nullptr && static_cast<int>(column_starts.size()) == n + 1 &&
           static_cast<long>(rows.size()) == lower.nonZeros() && given == order &&
           std::equal(column_starts.begin(), column_starts.end(), lower.outerIndexPtr()) &&
           std::equal(rows.begin(), rows.end(), lower.innerIndexPtr());
  }
};

CholmodSolver::CholmodSolver() : state_(std::make_unique<State>()) {}
CholmodSolver::~CholmodSolver() = default;

Status CholmodSolver::Factorize(const Eigen::SparseMatrix<double>& matrix,
                                const std::vector<int>& order) {
  const int n = static_cast<int>(matrix.rows());
  if (matrix.cols() != n || static_cast<int>(order.size()) != n) {
    return Status::InvalidArgument("CHOLMOD: a " + std::to_string(matrix.rows()) + " x " +
                                   std::to_string(matrix.cols()) + " matrix with an order of " +
                                   std::to_string(order.size()));
  }
  std::vector<char> seen(n, 0);
  for (int k : order) {
    if (k < 0 || k >= n || seen[k])
      return Status::InvalidArgument("CHOLMOD: the order is not a permutation");
    seen[k] = 1;
  }
  Eigen::SparseMatrix<double> lower = matrix.triangularView<Eigen::Lower>();
  lower.makeCompressed();
  cholmod_sparse view = LowerTriangleView(&lower);

  cholmod_common* c = &state_->common;
  if (!state_->Analyzed(lower, order)) {
    state_->Reset();
    UseGivenOrderLLt(c);
    std::vector<int> permutation(order);
    state_->factor = cholmod_analyze_p(&view, permutation.data(), nullptr, 0, c);
    if (state_->factor == nullptr) {
      return Status::Internal("CHOLMOD: analysis failed (status " + std::to_string(c->status) +
                              ")");
    }
    state_->column_starts.assign(lower.outerIndexPtr(), lower.outerIndexPtr() + n + 1);
    state_->rows.assign(lower.innerIndexPtr(), lower.innerIndexPtr() + lower.nonZeros());
    state_->order = order;
    ++state_->analyses;
  }
  const int ok = cholmod_factorize(&view, state_->factor, c);
  if (c->status == CHOLMOD_NOT_POSDEF) {
    const std::string column = std::to_string(state_->factor->minor);
    state_->Reset();
    return Status::FailedPrecondition("CHOLMOD: the matrix is not positive definite (column " +
                                      column + " of the factor)");
  }
  if (!ok || c->status != CHOLMOD_OK) {
    state_->Reset();
    return Status::Internal("CHOLMOD: factorization failed (status " + std::to_string(c->status) +
                            ")");
  }
  state_->size = n;
  return Status::Ok();
}

Status CholmodSolver::Solve(const Eigen::MatrixXd& b, Eigen::MatrixXd* x) const {
  if (state_->factor == nullptr)
    return Status::FailedPrecondition("CHOLMOD: Solve before Factorize");
  if (b.rows() != state_->size)
    return Status::InvalidArgument("CHOLMOD: right-hand side of the wrong size");
  return state_->Solve(b, x);
}

double CholmodSolver::LogDeterminant() const {
  const cholmod_factor* f = state_->factor;
  if (f == nullptr || state_->size == 0) return 0.0;
  const double* x = static_cast<const double*>(f->x);
  double sum = 0.0;  // of log L_jj (LL^T: final_ll, UseGivenOrderLLt)
  if (f->is_super) {
    // Supernode s holds columns super[s]..super[s+1]-1 as a dense column-major block of
    // pi[s+1] - pi[s] rows starting at x[px[s]], its diagonal on top.
    const int* super = static_cast<const int*>(f->super);
    const int* pi = static_cast<const int*>(f->pi);
    const int* px = static_cast<const int*>(f->px);
    for (size_t s = 0; s < f->nsuper; ++s) {
      const int rows = pi[s + 1] - pi[s];
      for (int j = 0; j < super[s + 1] - super[s]; ++j) sum += std::log(x[px[s] + j * rows + j]);
    }
  } else {
    const int* p = static_cast<const int*>(f->p);  // the diagonal first in each column
    for (size_t j = 0; j < f->n; ++j) sum += std::log(x[p[j]]);
  }
  return 2.0 * sum;
}

int CholmodSolver::analyses() const { return state_->analyses; }

std::vector<int> ExpandBlockOrder(const std::vector<int>& block_order, int block_size) {
  std::vector<int> order;
  order.reserve(block_order.size() * block_size);
  for (int block : block_order) {
    for (int r = 0; r < block_size; ++r) order.push_back(block * block_size + r);
  }
  return order;
}

}  // namespace internal
}  // namespace cairn
