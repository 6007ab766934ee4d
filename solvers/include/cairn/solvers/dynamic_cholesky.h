#ifndef CAIRN_SOLVERS_DYNAMIC_CHOLESKY_H_
#define CAIRN_SOLVERS_DYNAMIC_CHOLESKY_H_

#include <memory>
#include <vector>

#include <Eigen/Core>

#include "cairn/core/status.h"

namespace cairn::internal {

// Sparse columns of an n-row matrix (C of an update, or one row of A), built column by column;
// rows within a column are sorted and unique when Finish returns.
struct SparseColumns {
  std::vector<int> column_starts{0};
  std::vector<int> rows;
  std::vector<double> values;

  void Add(int row, double value) {
    rows.push_back(row);
    values.push_back(value);
  }
  void EndColumn() { column_starts.push_back(static_cast<int>(rows.size())); }
  int columns() const { return static_cast<int>(column_starts.size()) - 1; }
  void Clear() {
    column_starts.assign(1, 0);
    rows.clear();
    values.clear();
  }
  // Sorts each column's rows and sums repeats.
  void Finish();
};

// A sparse L D L^T factorization of a symmetric positive definite n x n matrix A, kept current
// as A changes (CHOLMOD's Modify module): A +- C C^T, and a row/column that was the identity's
// becoming A's. Scalars are eliminated in index order (no permutation: the caller orders them),
// so the scalars after the last one in use are free slots holding the identity.
class DynamicCholesky {
 public:
  DynamicCholesky();
  ~DynamicCholesky();  // not copyable: it owns a CHOLMOD factor

  // Factorizes A fresh: `upper`, n columns of its upper triangle (rows <= column, finished; a
  // free slot holds 1 on its diagonal alone). FailedPrecondition when A is not positive definite.
  Status Factorize(int n, const SparseColumns& upper);
  // A += C C^T (add) or A -= C C^T; C has n rows, finished (SparseColumns::Finish).
  // FailedPrecondition when the result is not positive definite (the factor is then unusable
  // until the next Factorize).
  Status Modify(bool add, const SparseColumns& c);
  // Row and column k of A, until now the identity's, become `row` (one column: entries at
  // indices <= k, the diagonal included, finished).
  Status AddRow(int k, const SparseColumns& row);
  // The rows of the factor that change when A's values change in entries whose row and column
  // are both in `changed` (any order, repeats allowed): those and their ancestors in the
  // factor's elimination tree, ascending.
  std::vector<int> RowsAffectedBy(const std::vector<int>& changed) const;
  // The flops of recomputing `rows` (RowsAffectedBy's answer) by RefactorizeRows: b^2 + b for
  // each listed column with b entries below the diagonal. All rows when null: a whole up-looking
  // factorization, b (b - 1) / 2 per column.
  double EliminationWork(const std::vector<int>* rows) const;
  // Recomputes the factor's `rows` (RowsAffectedBy's answer) after A changed by `change` (n
  // columns of the change's upper triangle, finished; entries only where both row and column
  // are listed, within the factor's pattern), keeping every other row. Reads only the listed
  // rows' own columns, as iSAM2 does with its cached subtrees: the rows below keep their
  // contribution to the listed ones. InvalidArgument, before anything is written, for rows that
  // are not ascending or miss an ancestor and for a change outside them or the pattern;
  // FailedPrecondition when the new A is not positive definite (the factor is then unusable
  // until the next Factorize).
  Status RefactorizeRows(const std::vector<int>& rows, const SparseColumns& change);
  // x = A^-1 b (b and x: n entries, or n x k for k right-hand sides).
  Status Solve(const Eigen::MatrixXd& b, Eigen::MatrixXd* x) const;
  // The rows and columns `scalars` (distinct, any order) of A^-1, in that order:
  // Y^T D^-1 Y with Y = L^-1 E (E: the identity's columns `scalars`), solved sparsely (Y's rows
  // are the scalars' elimination-tree ancestors, RowsAffectedBy's), so the cost is that of the
  // factor's columns on those paths, not of the whole factor. InvalidArgument for a scalar out
  // of range or repeated.
  Status InverseBlock(const std::vector<int>& scalars, Eigen::MatrixXd* block) const;

  bool factorized() const;
  int size() const { return n_; }
  double factor_nonzeros() const;

 private:
  // After a CHOLMOD call that returned `ok`: OK when the factor is of a positive definite
  // matrix (the pivots [changed_from, changed_to) checked against A's diagonal: the others
  // cannot have fallen), else the failure (FailedPrecondition when not positive definite) with
  // the factor freed.
  Status Finish(bool ok, const char* what, int changed_from, int changed_to);

  struct Cholmod;
  std::unique_ptr<Cholmod> cholmod_;
  int n_ = 0;
  std::vector<double> diagonal_;  // A's diagonal, kept with every change
};

}  // namespace cairn::internal

#endif  // CAIRN_SOLVERS_DYNAMIC_CHOLESKY_H_
