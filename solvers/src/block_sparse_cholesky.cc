#include "cairn/solvers/block_sparse_cholesky.h"

#include <algorithm>
#include <map>
#include <string>

#include <Eigen/Cholesky>

namespace cairn {
namespace internal {

Status BlockSparseCholesky::Analyze(const std::vector<int>& block_sizes,
                                    const std::vector<std::vector<int>>& adjacency,
                                    OrderingMethod method) {
  const int n = static_cast<int>(block_sizes.size());
  if (static_cast<int>(adjacency.size()) != n) {
    return Status::InvalidArgument("block Cholesky: " + std::to_string(adjacency.size()) +
                                   " adjacency lists for " + std::to_string(n) + " blocks");
  }
  for (int i = 0; i < n; ++i) {
    if (block_sizes[i] <= 0)
      return Status::InvalidArgument("block Cholesky: block " + std::to_string(i) +
                                     " has size <= 0");
  }
  double scalars = 0.0;
  for (int size : block_sizes) scalars += size;
  EliminationOrder order;
  CAIRN_RETURN_IF_ERROR(
      ChooseEliminationOrder(adjacency, n > 0 ? scalars / n : 1.0, method, &order));

  block_sizes_ = block_sizes;
  order_ = std::move(order);
  position_.assign(n, 0);
  for (int k = 0; k < n; ++k) position_[order_.order[k]] = k;
  scalar_offsets_.assign(n, 0);
  dimension_ = 0;
  for (int i = 0; i < n; ++i) {
    scalar_offsets_[i] = dimension_;
    dimension_ += block_sizes_[i];
  }

  // Symbolic factorization: the rows of column k are k's later neighbours and its children's
  // rows after k; the parent of k in the elimination tree is its first row.
  columns_.assign(n, Column());
  std::vector<std::vector<int>> children(n);
  std::vector<int> mark(n, -1);
  for (int k = 0; k < n; ++k) {
    std::vector<int>& rows = columns_[k].rows;
    auto add = [&](int row) {
      if (row > k && mark[row] != k) {
        mark[row] = k;
        rows.push_back(row);
      }
    };
    for (int neighbour : adjacency[order_.order[k]]) add(position_[neighbour]);
    for (int child : children[k]) {
      for (int row : columns_[child].rows) add(row);
    }
    std::sort(rows.begin(), rows.end());
    if (!rows.empty()) children[rows.front()].push_back(k);
    std::vector<int>().swap(children[k]);
  }
  for (int k = 0; k < n; ++k) {
    Column& column = columns_[k];
    const int size = block_sizes_[order_.order[k]];
    int offset = size;
    column.row_offsets.resize(column.rows.size());
    for (size_t r = 0; r < column.rows.size(); ++r) {
      column.row_offsets[r] = offset;
      offset += block_sizes_[order_.order[column.rows[r]]];
    }
    column.panel = Eigen::MatrixXd::Zero(offset, size);
    column.inverse.resize(0, 0);
  }
  inverse_ready_ = false;
  return Status::Ok();
}

void BlockSparseCholesky::SetZero() {
  for (Column& column : columns_) column.panel.setZero();
  inverse_ready_ = false;
}

int BlockSparseCholesky::OffsetIn(const Column& column, int column_index, int row) const {
  if (row == column_index) return 0;
  const auto it = std::lower_bound(column.rows.begin(), column.rows.end(), row);
  if (it == column.rows.end() || *it != row) return -1;
  return column.row_offsets[it - column.rows.begin()];
}

Status BlockSparseCholesky::AddBlock(int i, int j, const Eigen::Ref<const Eigen::MatrixXd>& value) {
  const int n = NumBlocks();
  if (i < 0 || j < 0 || i >= n || j >= n) {
    return Status::InvalidArgument("block Cholesky: block (" + std::to_string(i) + ", " +
                                   std::to_string(j) + ") outside " + std::to_string(n) +
                                   " blocks");
  }
  if (value.rows() != block_sizes_[i] || value.cols() != block_sizes_[j]) {
    return Status::InvalidArgument("block Cholesky: block (" + std::to_string(i) + ", " +
                                   std::to_string(j) + ") has the wrong size");
  }
  // Stored: the block at (later, earlier) in elimination numbering.
  const int pi = position_[i];
  const int pj = position_[j];
  const int low = std::min(pi, pj);
  const int high = std::max(pi, pj);
  Column& column = columns_[low];
  const int offset = OffsetIn(column, low, high);
  if (offset < 0) {
    return Status::InvalidArgument("block Cholesky: blocks " + std::to_string(i) + " and " +
                                   std::to_string(j) +
                                   " are not neighbours in the analyzed structure");
  }
  if (pi >= pj) {
    column.panel.block(offset, 0, value.rows(), value.cols()) += value;
  } else {
    column.panel.block(offset, 0, value.cols(), value.rows()) += value.transpose();
  }
  inverse_ready_ = false;
  return Status::Ok();
}

Status BlockSparseCholesky::Factorize(double relative_pivot_tolerance) {
  const int n = NumBlocks();
  diagonal_scale_.assign(n, 0.0);
  for (int k = 0; k < n; ++k) {
    const int size = columns_[k].panel.cols();
    diagonal_scale_[k] = columns_[k].panel.topRows(size).diagonal().cwiseAbs().maxCoeff();
  }
  log_determinant_ = 0.0;
  for (int k = 0; k < n; ++k) {
    Column& column = columns_[k];
    const int size = column.panel.cols();
    Eigen::LLT<Eigen::MatrixXd> llt(column.panel.topRows(size));
    const double threshold = relative_pivot_tolerance * diagonal_scale_[k];
    bool positive = llt.info() == Eigen::Success && diagonal_scale_[k] > 0.0;
    if (positive) {
      const Eigen::MatrixXd lower = llt.matrixL();
      positive = lower.diagonal().array().square().minCoeff() > threshold && lower.allFinite();
    }
    if (!positive) {
      return Status::FailedPrecondition(
          "block Cholesky: the matrix is not positive definite (pivot block of block " +
          std::to_string(order_.order[k]) + ")");
    }
    column.panel.topRows(size) = llt.matrixL();
    log_determinant_ += 2.0 * column.panel.topRows(size).diagonal().array().log().sum();
    EliminateColumn(k);
  }
  return Status::Ok();
}

// Column k's diagonal block already holds L_kk: scales the blocks below to L_ik = A_ik L_kk^-T
// and subtracts their outer products from the later columns (right-looking).
void BlockSparseCholesky::EliminateColumn(int k) {
  Column& column = columns_[k];
  const int size = column.panel.cols();
  const int below_rows = static_cast<int>(column.panel.rows()) - size;
  if (below_rows == 0) return;
  const Eigen::MatrixXd diagonal = column.panel.topRows(size);
  auto below = column.panel.bottomRows(below_rows);
  diagonal.triangularView<Eigen::Lower>().transpose().solveInPlace<Eigen::OnTheRight>(below);

  for (size_t a = 0; a < column.rows.size(); ++a) {
    const int target_index = column.rows[a];
    Column& target = columns_[target_index];
    const int target_size = target.panel.cols();
    const int start = column.row_offsets[a];
    const auto block_a = column.panel.middleRows(start, target_size);
    // Rows from block a on: the diagonal update and every later block's, in one product.
    const int rest = static_cast<int>(column.panel.rows()) - start;
    const Eigen::MatrixXd update = column.panel.middleRows(start, rest) * block_a.transpose();
    target.panel.topRows(target_size) -= update.topRows(target_size);
    size_t t = 0;
    for (size_t b = a + 1; b < column.rows.size(); ++b) {
      while (target.rows[t] != column.rows[b]) ++t;  // rows(k) after a lie within rows(target)
      const int rows_b = block_sizes_[order_.order[column.rows[b]]];
      target.panel.middleRows(target.row_offsets[t], rows_b) -=
          update.middleRows(column.row_offsets[b] - start, rows_b);
    }
  }
}

void BlockSparseCholesky::ComputeSelectedInverse() {
  for (int k = NumBlocks() - 1; k >= 0; --k) InvertColumn(k);
  inverse_ready_ = true;
}

// Z = A^-1 on column k's pattern from the columns after k (Takahashi):
//   Z_ck = -sum_{r in rows(k)} Z_cr U_rk  for c in rows(k),  U = L_below L_kk^-1,
//   Z_kk = L_kk^-T L_kk^-1 - sum_r U_rk^T Z_rk.
void BlockSparseCholesky::InvertColumn(int k) {
  Column& column = columns_[k];
  const int size = column.panel.cols();
  const int below_rows = static_cast<int>(column.panel.rows()) - size;
  const Eigen::MatrixXd diagonal = column.panel.topRows(size);
  Eigen::MatrixXd u = column.panel.bottomRows(below_rows);
  // Eigen's triangular solve touches the first coefficient even of an empty right-hand side.
  if (below_rows > 0) diagonal.triangularView<Eigen::Lower>().solveInPlace<Eigen::OnTheRight>(u);

  Eigen::MatrixXd z_below = Eigen::MatrixXd::Zero(below_rows, size);
  for (size_t a = 0; a < column.rows.size(); ++a) {
    const Column& other = columns_[column.rows[a]];
    const int size_a = other.panel.cols();
    const int offset_a = column.row_offsets[a] - size;
    const auto u_a = u.middleRows(offset_a, size_a);
    z_below.middleRows(offset_a, size_a).noalias() -= other.inverse.topRows(size_a) * u_a;
    size_t t = 0;
    for (size_t b = a + 1; b < column.rows.size(); ++b) {
      while (other.rows[t] != column.rows[b]) ++t;
      const int size_b = block_sizes_[order_.order[column.rows[b]]];
      const int offset_b = column.row_offsets[b] - size;
      const auto z_ba = other.inverse.middleRows(other.row_offsets[t], size_b);  // Z(b, a)
      z_below.middleRows(offset_b, size_b).noalias() -= z_ba * u_a;
      z_below.middleRows(offset_a, size_a).noalias() -=
          z_ba.transpose() * u.middleRows(offset_b, size_b);
    }
  }
  Eigen::MatrixXd inverse_diagonal = Eigen::MatrixXd::Identity(size, size);
  diagonal.triangularView<Eigen::Lower>().solveInPlace(inverse_diagonal);  // L_kk^-1
  Eigen::MatrixXd z_diagonal = inverse_diagonal.transpose() * inverse_diagonal;
  if (below_rows > 0) z_diagonal.noalias() -= u.transpose() * z_below;
  column.inverse.resize(column.panel.rows(), size);
  column.inverse.topRows(size) = 0.5 * (z_diagonal + z_diagonal.transpose());
  column.inverse.bottomRows(below_rows) = z_below;
}

bool BlockSparseCholesky::OnPattern(int i, int j) const {
  const int low = std::min(position_[i], position_[j]);
  const int high = std::max(position_[i], position_[j]);
  return OffsetIn(columns_[low], low, high) >= 0;
}

Eigen::MatrixXd BlockSparseCholesky::InverseBlock(int i, int j) const {
  const int pi = position_[i];
  const int pj = position_[j];
  const int low = std::min(pi, pj);
  const int high = std::max(pi, pj);
  const int offset = inverse_ready_ ? OffsetIn(columns_[low], low, high) : -1;
  if (offset >= 0) {
    const Column& column = columns_[low];
    const Eigen::MatrixXd block =
        column.inverse.block(offset, 0, block_sizes_[order_.order[high]], column.inverse.cols());
    if (pi == pj) return block;
    return pi > pj ? block : Eigen::MatrixXd(block.transpose());
  }
  // Off the pattern: column by column of block j, A^-1 e.
  Eigen::MatrixXd result(block_sizes_[i], block_sizes_[j]);
  Eigen::VectorXd unit = Eigen::VectorXd::Zero(dimension_);
  for (int c = 0; c < block_sizes_[j]; ++c) {
    unit[scalar_offsets_[j] + c] = 1.0;
    result.col(c) = Solve(unit).segment(scalar_offsets_[i], block_sizes_[i]);
    unit[scalar_offsets_[j] + c] = 0.0;
  }
  return result;
}

Eigen::VectorXd BlockSparseCholesky::Solve(const Eigen::VectorXd& b) const {
  const int n = NumBlocks();
  std::vector<int> elimination_offsets(n + 1, 0);
  for (int k = 0; k < n; ++k)
    elimination_offsets[k + 1] = elimination_offsets[k] + block_sizes_[order_.order[k]];
  Eigen::VectorXd y(dimension_);
  for (int k = 0; k < n; ++k) {
    const int original = order_.order[k];
    y.segment(elimination_offsets[k], block_sizes_[original]) =
        b.segment(scalar_offsets_[original], block_sizes_[original]);
  }
  // L y' = y, then L^T x = y'.
  for (int k = 0; k < n; ++k) {
    const Column& column = columns_[k];
    const int size = column.panel.cols();
    auto y_k = y.segment(elimination_offsets[k], size);
    column.panel.topRows(size).triangularView<Eigen::Lower>().solveInPlace(y_k);
    for (size_t r = 0; r < column.rows.size(); ++r) {
      const int row = column.rows[r];
      const int rows = block_sizes_[order_.order[row]];
      y.segment(elimination_offsets[row], rows).noalias() -=
          column.panel.middleRows(column.row_offsets[r], rows) * y_k;
    }
  }
  for (int k = n - 1; k >= 0; --k) {
    const Column& column = columns_[k];
    const int size = column.panel.cols();
    auto y_k = y.segment(elimination_offsets[k], size);
    for (size_t r = 0; r < column.rows.size(); ++r) {
      const int row = column.rows[r];
      const int rows = block_sizes_[order_.order[row]];
      y_k.noalias() -= column.panel.middleRows(column.row_offsets[r], rows).transpose() *
                       y.segment(elimination_offsets[row], rows);
    }
    column.panel.topRows(size).triangularView<Eigen::Lower>().transpose().solveInPlace(y_k);
  }
  Eigen::VectorXd x(dimension_);
  for (int k = 0; k < n; ++k) {
    const int original = order_.order[k];
    x.segment(scalar_offsets_[original], block_sizes_[original]) =
        y.segment(elimination_offsets[k], block_sizes_[original]);
  }
  return x;
}

long BlockSparseCholesky::FactorEntries() const {
  long entries = 0;
  for (const Column& column : columns_) entries += static_cast<long>(column.panel.size());
  return entries;
}

Eigen::MatrixXd BlockSparseCholesky::ForwardSolveGram(
    const std::vector<std::pair<int, Eigen::MatrixXd>>& rhs) const {
  const Eigen::Index k = rhs.empty() ? 0 : rhs.front().second.cols();
  Eigen::MatrixXd gram = Eigen::MatrixXd::Zero(k, k);
  // The rows of Y not yet solved, by elimination position: column p of L adds only to the rows
  // of its pattern, which lie after p, so the smallest position is always final.
  std::map<int, Eigen::MatrixXd> pending;
  for (const auto& [block, value] : rhs) {
    auto [entry, inserted] = pending.try_emplace(position_[block], value);
    if (!inserted) entry->second += value;
  }
  while (!pending.empty()) {
    const int p = pending.begin()->first;
    Eigen::MatrixXd y = std::move(pending.begin()->second);
    pending.erase(pending.begin());
    const Column& column = columns_[p];
    const int size = column.panel.cols();
    column.panel.topRows(size).triangularView<Eigen::Lower>().solveInPlace(y);
    gram.noalias() += y.transpose() * y;
    for (size_t r = 0; r < column.rows.size(); ++r) {
      const int row = column.rows[r];
      const int rows = block_sizes_[order_.order[row]];
      auto [entry, inserted] = pending.try_emplace(row, Eigen::MatrixXd::Zero(rows, k));
      entry->second.noalias() -= column.panel.middleRows(column.row_offsets[r], rows) * y;
    }
  }
  return gram;
}

}  // namespace internal
}  // namespace cairn
