#include "cairn/solvers/dynamic_cholesky.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <string>
#include <utility>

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
  // Nothing to change (also when every column is empty: CHOLMOD refuses a C without entries).
  if (c.rows.empty()) return Status::Ok();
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

// y[rows[q]] += scale * values[q] for q in [begin, end): the inner loop of both passes.
void AddScaledColumn(const int* __restrict rows, const double* __restrict values, int begin,
                     int end, double scale, double* __restrict y) {
  for (int q = begin; q < end; ++q) y[rows[q]] += values[q] * scale;
}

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
  // A column with b entries below the diagonal: up-looking, its row at the m-th of them reads
  // the m - 1 above it, b (b - 1) / 2 in all. Re-eliminating listed rows reads only the listed
  // columns (a listed column's rows are its ancestors: all listed), twice: b (b + 1) / 2 + b for
  // their old product L D L^T, b (b - 1) / 2 for the new rows.
  std::vector<char> listed;
  if (rows != nullptr) {
    listed.assign(n_, 0);
    for (int k : *rows) listed[k] = 1;
  }
  double work = 0.0;
  for (int j = 0; j < n_; ++j) {
    const double b = columns.counts[j] - 1.0;
    if (rows == nullptr) {
      work += 0.5 * b * (b - 1.0);
    } else if (listed[j]) {
      work += b * (b + 1.0);
    }
  }
  return work;
}

Status DynamicCholesky::RefactorizeRows(const std::vector<int>& rows, const SparseColumns& change) {
  if (!factorized()) return Status::FailedPrecondition("no factorization to refactorize");
  const cholmod_factor& factor = *cholmod_->holder.factor;
  if (factor.is_super || factor.is_ll || factor.xtype != CHOLMOD_REAL)
    return Status::FailedPrecondition("partial refactorization: not a simplicial LDL^T factor");
  if (change.columns() != n_)
    return Status::InvalidArgument("partial refactorization: the change's columns do not match");
  const FactorColumns columns(factor);
  const auto refuse = [](const char* why) {
    return Status::InvalidArgument(std::string("partial refactorization: ") + why);
  };
  // Checked before any write: `rows` ascending and closed under the elimination tree's parents
  // (a row recomputed before one it reads, or a missing ancestor, would be silently wrong), the
  // change within the listed rows' upper triangle and the factor's pattern.
  std::vector<int> index_of(n_, -1);  // of a listed row in `rows`
  for (size_t r = 0; r < rows.size(); ++r) {
    if (rows[r] < 0 || rows[r] >= n_ || (r > 0 && rows[r] <= rows[r - 1]))
      return refuse("rows not ascending in range");
    index_of[rows[r]] = static_cast<int>(r);
  }
  for (int k : rows) {
    if (const int parent = columns.Parent(k); parent >= 0 && index_of[parent] < 0)
      return refuse("rows miss an ancestor");
  }
  for (int k = 0; k < n_; ++k) {
    for (int q = change.column_starts[k]; q < change.column_starts[k + 1]; ++q) {
      const int row = change.rows[q];
      if (row < 0) return refuse("the change has a row out of range");
      if (row > k) return refuse("the change has an entry below the diagonal");
      if (index_of[k] < 0 || index_of[row] < 0)
        return refuse("the change has an entry outside the listed rows");
    }
  }
  // The listed rows and columns, S, hold every ancestor of theirs; the others, U, none. With
  // A's change confined to S x S, L's rows in U and L(S, U) keep their values (L(S, U) D_U
  // L_UU^T = A(S, U)), and so does L(S, U) D_U L(S, U)^T = A_SS - L_SS D_S L_SS^T. The new
  // L_SS D_S L_SS^T is the old one plus the change: nothing outside S is read (iSAM2's cached
  // contributions of the subtrees below).
  //
  // Row k's pattern within S: the part of k's subtree in S whose columns reach row k (connected,
  // S holding every ancestor of its rows), found through the tree's children in S.
  std::vector<int> child_starts(rows.size() + 1, 0);
  for (int k : rows) {
    if (const int parent = columns.Parent(k); parent >= 0) ++child_starts[index_of[parent] + 1];
  }
  for (size_t r = 0; r < rows.size(); ++r) child_starts[r + 1] += child_starts[r];
  std::vector<int> children(child_starts.back());
  std::vector<int> next(child_starts.begin(), child_starts.end() - 1);
  for (int k : rows) {
    if (const int parent = columns.Parent(k); parent >= 0) children[next[index_of[parent]]++] = k;
  }
  // Pass 1, reading the old factor only: each row's pattern in S, ascending (column j and the
  // position of L(k, j) in column j's arrays), and M = L_SS D_S L_SS^T + change there: M(j, k)
  // in `products`, M(k, k) in `pivots`.
  std::vector<int> pattern_starts{0};
  std::vector<std::pair<int, int>> pattern;  // (j, position of L(k, j))
  std::vector<double> products, pivots(rows.size()), diagonal_changes(rows.size(), 0.0);
  std::vector<double> y(n_, 0.0);
  std::vector<int> in_row(n_, -1);  // in_row[j] == k: L(k, j) is in row k's pattern
  std::vector<int> stack;
  for (size_t r = 0; r < rows.size(); ++r) {
    const int k = rows[r];
    const size_t begin = pattern.size();
    stack.assign(1, k);
    while (!stack.empty()) {
      const int x = index_of[stack.back()];
      stack.pop_back();
      for (int c = child_starts[x]; c < child_starts[x + 1]; ++c) {
        const int child = children[c];
        const int at = columns.Find(child, k);
        if (at < 0) continue;
        in_row[child] = k;
        pattern.emplace_back(child, at);
        stack.push_back(child);
      }
    }
    std::sort(pattern.begin() + begin, pattern.end());
    double pivot = columns.values[columns.starts[k]];  // D_k L(k, k)^2
    for (size_t p = begin; p < pattern.size(); ++p) {
      const auto [j, at] = pattern[p];
      const double l_kj = columns.values[at];
      const double w = l_kj * columns.values[columns.starts[j]];  // L(k, j) D_j
      y[j] += w;                                                  // L(j, j) = 1
#ifndef NDEBUG
      // A Cholesky factor's pattern is closed: the rows between j and k are in row k's (CHOLMOD's
      // factorization, update and row addition keep it so; checked in debug builds only, the
      // check costs a tenth of the kernel).
      for (int q = columns.starts[j] + 1; q < at; ++q) {
        if (in_row[columns.rows[q]] != k)
          return Status::Internal("partial refactorization: pattern not closed");
      }
#endif
      AddScaledColumn(columns.rows, columns.values, columns.starts[j] + 1, at, w, y.data());
      pivot += l_kj * w;
    }
    for (int q = change.column_starts[k]; q < change.column_starts[k + 1]; ++q) {
      const int row = change.rows[q];
      if (row == k) {
        diagonal_changes[r] += change.values[q];
      } else if (in_row[row] == k) {
        y[row] += change.values[q];
      } else {
        return refuse("the change has an entry outside the factor's pattern");
      }
    }
    pivots[r] = pivot + diagonal_changes[r];
    for (size_t p = begin; p < pattern.size(); ++p) {
      products.push_back(y[pattern[p].first]);
      y[pattern[p].first] = 0.0;
    }
    pattern_starts.push_back(static_cast<int>(pattern.size()));
  }
  // Pass 2, up-looking elimination of M, row by row (the rows before it are final): with y = M's
  // column k above the diagonal, L(k, j) = y_j / D_j and y -= L(:, j) y_j over the row's pattern
  // in ascending order, D_k = M_kk - sum_j L(k, j) y_j.
  for (size_t r = 0; r < rows.size(); ++r) {
    const int k = rows[r];
    for (int p = pattern_starts[r]; p < pattern_starts[r + 1]; ++p)
      y[pattern[p].first] = products[p];
    double d = pivots[r];
    for (int p = pattern_starts[r]; p < pattern_starts[r + 1]; ++p) {
      const auto [j, at] = pattern[p];
      const double yj = y[j];
      y[j] = 0.0;
      AddScaledColumn(columns.rows, columns.values, columns.starts[j] + 1, at, -yj, y.data());
      const double l = yj / columns.values[columns.starts[j]];
      d -= l * yj;
      columns.values[at] = l;
    }
    diagonal_[k] += diagonal_changes[r];
    if (!(d > kRelativePivotTolerance * diagonal_[k]) || !std::isfinite(d)) {
      cholmod_->holder.Free();
      n_ = 0;
      return Status::FailedPrecondition(
          "partial refactorization: the normal equations are not positive definite (a vertex is "
          "not fully determined by its factors)");
    }
    columns.values[columns.starts[k]] = d;
  }
  return Status::Ok();
}

Status DynamicCholesky::Solve(const Eigen::MatrixXd& b, Eigen::MatrixXd* x) const {
  if (!factorized()) return Status::FailedPrecondition("no factorization to solve with");
  return cholmod_->holder.Solve(b, x);
}

Status DynamicCholesky::InverseBlock(const std::vector<int>& scalars,
                                     Eigen::MatrixXd* block) const {
  if (!factorized()) return Status::FailedPrecondition("no factorization to invert");
  const cholmod_factor& factor = *cholmod_->holder.factor;
  if (factor.is_super || factor.is_ll || factor.xtype != CHOLMOD_REAL)
    return Status::FailedPrecondition("inverse block: not a simplicial LDL^T factor");
  std::vector<char> seen(n_, 0);
  for (int s : scalars) {
    if (s < 0 || s >= n_ || seen[s])
      return Status::InvalidArgument("inverse block: scalar " + std::to_string(s) +
                                     (s < 0 || s >= n_ ? " out of range" : " repeated"));
    seen[s] = 1;
  }
  const FactorColumns columns(factor);
  // Y's nonzero rows: the scalars' ancestors (every row L's columns on those paths reach).
  const std::vector<int> reach = RowsAffectedBy(scalars);
  std::vector<int> position(n_, -1);
  for (size_t p = 0; p < reach.size(); ++p) position[reach[p]] = static_cast<int>(p);
  const Eigen::Index k = static_cast<Eigen::Index>(scalars.size());
  Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> y =
      Eigen::MatrixXd::Zero(static_cast<Eigen::Index>(reach.size()), k);
  for (Eigen::Index c = 0; c < k; ++c) y(position[scalars[c]], c) = 1.0;
  // Forward substitution with the unit L, column by column in elimination order; then D^-1.
  Eigen::VectorXd inverse_pivots(static_cast<Eigen::Index>(reach.size()));
  for (size_t p = 0; p < reach.size(); ++p) {
    const int j = reach[p];
    const int start = columns.starts[j];
    inverse_pivots(static_cast<Eigen::Index>(p)) = 1.0 / columns.values[start];
    for (int q = start + 1; q < start + columns.counts[j]; ++q)
      y.row(position[columns.rows[q]]) -= columns.values[q] * y.row(static_cast<Eigen::Index>(p));
  }
  *block = y.transpose() * inverse_pivots.asDiagonal() * y;
  return Status::Ok();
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
