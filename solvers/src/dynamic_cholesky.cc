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

Status DynamicCholesky::Factorize(int n, const SparseColumns& upper) {
  CholmodFactor& holder = cholmod_->holder;
  holder.Free();
  n_ = 0;
  cholmod_sparse a = ColumnsView(n, upper);
  a.stype = 1;
  holder.factor = cholmod_analyze(&a, &holder.common);
  if (holder.factor == nullptr) return CholmodFailure("analysis", holder.common);
  n_ = n;
  diagonal_.assign(n, 0.0);
  for (int j = 0; j < n; ++j) {
    const int last = upper.column_starts[j + 1] - 1;  // rows sorted: the diagonal is last
    if (last >= upper.column_starts[j] && upper.rows[last] == j) diagonal_[j] = upper.values[last];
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

namespace {

// A simplicial LDL^T factor's arrays: column j holds counts[j] entries from starts[j] on, the
// diagonal (D_j) first, then the rows below it in ascending order.
struct FactorColumns {
  const int* starts;
  const int* rows;
  const int* counts;
  double* values;

  explicit FactorColumns(const cholmod_factor& factor)
      : starts(static_cast<const int*>(factor.p)),
        rows(static_cast<const int*>(factor.i)),
        counts(static_cast<const int*>(factor.nz)),
        values(static_cast<double*>(factor.x)) {}
  // The elimination tree: a column's first row below the diagonal, -1 at a root.
  int Parent(int j) const { return counts[j] > 1 ? rows[starts[j] + 1] : -1; }
  // The position of row `row` in column j below the diagonal, -1 when not in its pattern.
  int Find(int j, int row) const {
    const int* begin = rows + starts[j] + 1;
    const int* end = rows + starts[j] + counts[j];
    const int* at = std::lower_bound(begin, end, row);
    return at != end && *at == row ? static_cast<int>(at - rows) : -1;
  }
};

}  // namespace

std::vector<int> DynamicCholesky::RowsAffectedBy(const std::vector<int>& changed) const {
  std::vector<int> rows;
  if (!factorized()) return rows;
  const FactorColumns columns(*cholmod_->holder.factor);
  std::vector<char> marked(n_, 0);
  for (int j : changed) {
    for (int k = j; k >= 0 && !marked[k]; k = columns.Parent(k)) {
      marked[k] = 1;
      rows.push_back(k);
    }
  }
  std::sort(rows.begin(), rows.end());
  return rows;
}

double DynamicCholesky::EliminationWork(const std::vector<int>* rows) const {
  if (!factorized()) return 0.0;
  const FactorColumns columns(*cholmod_->holder.factor);
  // Up-looking, L(k, j) costs the entries of column j between j and k: for a column with b
  // entries below the diagonal whose last m rows are recomputed, m (2b - m - 1) / 2. The rows
  // listed are closed under ancestors, and a column's rows lie on one path to the root: those
  // listed are a suffix of it.
  std::vector<char> listed;
  if (rows != nullptr) {
    listed.assign(n_, 0);
    for (int k : *rows) listed[k] = 1;
  }
  double work = 0.0;
  for (int j = 0; j < n_; ++j) {
    const int* begin = columns.rows + columns.starts[j] + 1;
    const int* end = columns.rows + columns.starts[j] + columns.counts[j];
    const double b = static_cast<double>(end - begin);
    const double m = rows == nullptr
                         ? b
                         : static_cast<double>(end - std::partition_point(begin, end, [&](int r) {
                                                 return !listed[r];
                                               }));
    work += 0.5 * m * (2.0 * b - m - 1.0);
  }
  return work;
}

Status DynamicCholesky::RefactorizeRows(const std::vector<int>& rows, const SparseColumns& upper) {
  if (!factorized()) return Status::FailedPrecondition("no factorization to refactorize");
  const cholmod_factor& factor = *cholmod_->holder.factor;
  if (factor.is_super || factor.is_ll || factor.xtype != CHOLMOD_REAL)
    return Status::FailedPrecondition("partial refactorization: not a simplicial LDL^T factor");
  if (upper.columns() != n_)
    return Status::InvalidArgument("partial refactorization: A's columns do not match");
  const FactorColumns columns(factor);
  // `rows` ascending and closed under the elimination tree's parents (checked before any write:
  // a row recomputed before one it reads, or a missing ancestor, would be silently wrong).
  {
    std::vector<char> listed(n_, 0);
    for (size_t r = 0; r < rows.size(); ++r) {
      if (rows[r] < 0 || rows[r] >= n_ || (r > 0 && rows[r] <= rows[r - 1]))
        return Status::InvalidArgument("partial refactorization: rows not ascending in range");
      listed[rows[r]] = 1;
    }
    for (int k : rows) {
      if (const int parent = columns.Parent(k); parent >= 0 && !listed[parent])
        return Status::InvalidArgument("partial refactorization: rows miss an ancestor");
    }
  }
  // The elimination tree's children, for each row's pattern.
  std::vector<int> child_starts(n_ + 1, 0);
  for (int j = 0; j < n_; ++j) {
    if (const int parent = columns.Parent(j); parent >= 0) ++child_starts[parent + 1];
  }
  for (int j = 0; j < n_; ++j) child_starts[j + 1] += child_starts[j];
  std::vector<int> children(child_starts[n_]);
  std::vector<int> next(child_starts.begin(), child_starts.end() - 1);
  for (int j = 0; j < n_; ++j) {
    if (const int parent = columns.Parent(j); parent >= 0) children[next[parent]++] = j;
  }
  // Up-looking elimination of each row k in turn (the rows before it are final): with y = A's
  // entries above the diagonal in column k, L(k, j) = y_j / D_j and y -= L(:, j) y_j over the
  // row's pattern in ascending order, D_k = A_kk - sum_j L(k, j) y_j.
  std::vector<double> y(n_, 0.0);
  std::vector<int> in_row(n_, -1);    // in_row[j] == k: L(k, j) is in row k's pattern
  std::vector<int> position(n_, -1);  // of L(k, j) in column j's arrays
  std::vector<int> pattern, stack;
  const auto fail = [&](const char* why) {
    cholmod_->holder.Free();
    n_ = 0;
    return Status::FailedPrecondition(std::string("partial refactorization: ") + why);
  };
  for (int k : rows) {
    // Row k's pattern: the part of k's subtree whose columns reach row k (a connected subtree
    // in a Cholesky factor's pattern).
    pattern.clear();
    stack.assign(1, k);
    while (!stack.empty()) {
      const int x = stack.back();
      stack.pop_back();
      for (int c = child_starts[x]; c < child_starts[x + 1]; ++c) {
        const int child = children[c];
        const int at = columns.Find(child, k);
        if (at < 0) continue;
        in_row[child] = k;
        position[child] = at;
        pattern.push_back(child);
        stack.push_back(child);
      }
    }
    std::sort(pattern.begin(), pattern.end());
    double d = 0.0;
    for (int q = upper.column_starts[k]; q < upper.column_starts[k + 1]; ++q) {
      const int row = upper.rows[q];
      if (row == k) {
        d += upper.values[q];
      } else if (row < k && in_row[row] == k) {
        y[row] += upper.values[q];
      } else {
        return fail("an entry of A outside the factor's pattern");
      }
    }
    diagonal_[k] = d;
    for (int j : pattern) {
      const double yj = y[j];
      y[j] = 0.0;
      const int begin = columns.starts[j];
      for (int q = begin + 1; q < position[j]; ++q) {
        const int row = columns.rows[q];
        if (in_row[row] != k) return fail("the factor's pattern is not closed");
        y[row] -= columns.values[q] * yj;
      }
      const double l = yj / columns.values[begin];
      d -= l * yj;
      columns.values[position[j]] = l;
    }
    if (!(d > kRelativePivotTolerance * diagonal_[k]) || !std::isfinite(d)) {
      return fail(
          "the normal equations are not positive definite (a vertex is not fully "
          "determined by its factors)");
    }
    columns.values[columns.starts[k]] = d;
  }
  return Status::Ok();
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
