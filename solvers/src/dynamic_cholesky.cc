#include "cairn/solvers/dynamic_cholesky.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <string>

#include "cholmod_view.h"

namespace cairn::internal {

void SparseColumns::Finish() {
  std::vector<int> order;
  std::vector<int> new_rows;
  std::vector<double> new_values;
  std::vector<int> new_starts{0};
  for (int c = 0; c < columns(); ++c) {
    order.resize(column_starts[c + 1] - column_starts[c]);
    std::iota(order.begin(), order.end(), column_starts[c]);
    std::sort(order.begin(), order.end(), [&](int a, int b) { return rows[a] < rows[b]; });
    for (size_t k = 0; k < order.size(); ++k) {
      const int row = rows[order[k]];
      if (k > 0 && new_rows.back() == row &&
          static_cast<int>(new_rows.size()) > new_starts.back()) {
        new_values.back() += values[order[k]];
      } else {
        new_rows.push_back(row);
        new_values.push_back(values[order[k]]);
      }
    }
    new_starts.push_back(static_cast<int>(new_rows.size()));
  }
  column_starts = std::move(new_starts);
  rows = std::move(new_rows);
  values = std::move(new_values);
}

struct DynamicCholesky::Cholmod {
  mutable CholmodFactor holder;
};

DynamicCholesky::DynamicCholesky() : cholmod_(std::make_unique<Cholmod>()) {
  cholmod_common& common = cholmod_->holder.common;
  // Eliminate in the given index order, simplicial LDL^T left unpacked with room to grow: the
  // form CHOLMOD's update, downdate and row addition work on.
  common.nmethods = 1;
  common.method[0].ordering = CHOLMOD_NATURAL;
  common.postorder = 0;
  common.supernodal = CHOLMOD_SIMPLICIAL;
  common.final_asis = 0;
  common.final_super = 0;
  common.final_ll = 0;
  common.final_pack = 0;
  common.final_monotonic = 1;
  common.quick_return_if_not_posdef = 1;
}

DynamicCholesky::~DynamicCholesky() = default;

namespace {

cholmod_sparse ColumnsView(int n, const SparseColumns& c) {
  cholmod_sparse view = {};
  view.nrow = static_cast<size_t>(n);
  view.ncol = static_cast<size_t>(c.columns());
  view.nzmax = std::max<size_t>(1, c.rows.size());
  view.p = const_cast<int*>(c.column_starts.data());
  view.i = const_cast<int*>(c.rows.data());
  view.x = const_cast<double*>(c.values.data());
  view.stype = 0;
  view.itype = CHOLMOD_INT;
  view.xtype = CHOLMOD_REAL;
  view.dtype = CHOLMOD_DOUBLE;
  view.sorted = 1;
  view.packed = 1;
  return view;
}

Status CholmodFailure(const char* what, const cholmod_common& common) {
  if (common.status == CHOLMOD_NOT_POSDEF) {
    return Status::FailedPrecondition(std::string(what) +
                                      ": the normal equations are not positive definite (a "
                                      "vertex is not fully determined by its factors)");
  }
  return Status::Internal(std::string("CHOLMOD: ") + what + " failed (status " +
                          std::to_string(common.status) + ")");
}

// A pivot D_k below this fraction of its matrix entry A_kk is a rounding error of a singular
// matrix (in exact arithmetic 0 < D_k <= A_kk).
constexpr double kRelativePivotTolerance = 1e-13;

// Whether pivots D[begin, end) are positive, finite and not lost to rounding against their
// diagonal entries of A (CHOLMOD flags only D = 0 in an LDL^T factor).
bool PositivePivots(const cholmod_factor& factor, const std::vector<double>& diagonal, size_t begin,
                    size_t end) {
  const int* starts = static_cast<const int*>(factor.p);
  const double* values = static_cast<const double*>(factor.x);
  for (size_t j = begin; j < end; ++j) {
    const double d = values[starts[j]];
    if (!(d > kRelativePivotTolerance * diagonal[j]) || !std::isfinite(d)) return false;
  }
  return true;
}

}  // namespace

Status DynamicCholesky::Finish(bool ok, const char* what, int changed_from, int changed_to) {
  CholmodFactor& holder = cholmod_->holder;
  if (ok && holder.common.status == CHOLMOD_OK && holder.factor->minor == holder.factor->n &&
      PositivePivots(*holder.factor, diagonal_, changed_from, changed_to)) {
    return Status::Ok();
  }
  if (ok && holder.common.status == CHOLMOD_OK) holder.common.status = CHOLMOD_NOT_POSDEF;
  Status status = CholmodFailure(what, holder.common);
  holder.Free();
  n_ = 0;
  return status;
}

Status DynamicCholesky::Factorize(int n, const std::vector<int>& column_starts,
                                  const std::vector<int>& rows, const std::vector<double>& values) {
  CholmodFactor& holder = cholmod_->holder;
  holder.Free();
  n_ = 0;
  cholmod_sparse a =
      LowerTriangleView(n, rows.size(), const_cast<int*>(column_starts.data()),
                        const_cast<int*>(rows.data()), const_cast<double*>(values.data()));
  holder.factor = cholmod_analyze(&a, &holder.common);
  if (holder.factor == nullptr) return CholmodFailure("analysis", holder.common);
  n_ = n;
  diagonal_.assign(n, 0.0);
  for (int j = 0; j < n; ++j) {
    for (int p = column_starts[j]; p < column_starts[j + 1]; ++p) {
      if (rows[p] == j) diagonal_[j] = values[p];
    }
  }
  return Finish(cholmod_factorize(&a, holder.factor, &holder.common), "factorization", 0, n);
}

Status DynamicCholesky::Modify(bool add, const SparseColumns& c) {
  if (c.columns() == 0) return Status::Ok();
  CholmodFactor& holder = cholmod_->holder;
  cholmod_sparse view = ColumnsView(n_, c);
  const double sign = add ? 1.0 : -1.0;
  for (size_t p = 0; p < c.rows.size(); ++p)
    diagonal_[c.rows[p]] += sign * c.values[p] * c.values[p];
  // An update only raises pivots; a downdate may lower any.
  return Finish(cholmod_updown(add ? 1 : 0, &view, holder.factor, &holder.common),
                add ? "update" : "downdate", 0, add ? 0 : n_);
}

Status DynamicCholesky::AddRow(int k, const SparseColumns& row) {
  CholmodFactor& holder = cholmod_->holder;
  cholmod_sparse view = ColumnsView(n_, row);
  diagonal_[k] = row.rows.empty() || row.rows.back() != k ? 0.0 : row.values.back();
  // `row` has no entries below k: pivot k alone changes.
  return Finish(cholmod_rowadd(static_cast<size_t>(k), &view, holder.factor, &holder.common),
                "row addition", k, k + 1);
}

Status DynamicCholesky::RefactorizeFrom(int first, const SparseColumns& upper) {
  if (!factorized()) return Status::FailedPrecondition("no factorization to refactorize");
  CholmodFactor& holder = cholmod_->holder;
  cholmod_factor* factor = holder.factor;
  const int* starts = static_cast<const int*>(factor->p);
  const int* rows = static_cast<const int*>(factor->i);
  int* counts = static_cast<int*>(factor->nz);
  double* values = static_cast<double*>(factor->x);
  // Rows and columns first.. become the identity's (what cholmod_rowfac starts from): columns
  // before `first` keep their entries above row `first` (each column's rows are sorted, the
  // diagonal first); later columns keep their diagonal alone, D = 1.
  for (int j = 0; j < first; ++j) {
    const int* begin = rows + starts[j];
    const int* end = begin + counts[j];
    if (counts[j] > 1 && end[-1] >= first) {
      counts[j] = static_cast<int>(std::lower_bound(begin + 1, end, first) - begin);
    }
  }
  for (int j = first; j < n_; ++j) {
    counts[j] = 1;
    values[starts[j]] = 1.0;
  }
  for (int j = first; j < n_; ++j) {
    const int last = upper.column_starts[j + 1] - 1;
    diagonal_[j] =
        last >= upper.column_starts[j] && upper.rows[last] == j ? upper.values[last] : 0.0;
  }
  cholmod_sparse view = ColumnsView(n_, upper);
  view.stype = 1;
  double beta[2] = {0.0, 0.0};
  return Finish(cholmod_rowfac(&view, nullptr, beta, static_cast<size_t>(first),
                               static_cast<size_t>(n_), factor, &holder.common),
                "partial refactorization", first, n_);
}

Status DynamicCholesky::Solve(const Eigen::MatrixXd& b, Eigen::MatrixXd* x) const {
  if (!factorized()) return Status::FailedPrecondition("no factorization to solve with");
  return cholmod_->holder.Solve(b, x);
}

bool DynamicCholesky::factorized() const { return cholmod_->holder.factor != nullptr && n_ > 0; }

double DynamicCholesky::factor_nonzeros() const {
  const cholmod_factor* factor = cholmod_->holder.factor;
  if (factor == nullptr || factor->is_super || factor->xtype == CHOLMOD_PATTERN) return 0.0;
  // A simplicial factor's column k holds nz[k] entries, the diagonal (D) first.
  const int* counts = static_cast<const int*>(factor->nz);
  double total = 0.0;
  for (size_t k = 0; k < factor->n; ++k) total += counts[k];
  return total;
}

}  // namespace cairn::internal
