#include "block_normal_equations.h"

#include <algorithm>
#include <string>

#include <cholmod.h>

#include "cairn/core/vertex.h"
#include "cholmod_view.h"

namespace cairn::internal {

struct BlockNormalEquations::Cholmod : CholmodFactor {
  bool factorized = false;
  double factor_nonzeros = 0.0;
};

BlockNormalEquations::BlockNormalEquations() : cholmod_(std::make_unique<Cholmod>()) {}
BlockNormalEquations::~BlockNormalEquations() = default;

Status BlockNormalEquations::Analyze(const std::vector<int>& tangent_sizes,
                                     const std::vector<std::vector<int>>& neighbours,
                                     const std::vector<int>& block_order) {
  const int blocks = static_cast<int>(tangent_sizes.size());
  if (static_cast<int>(neighbours.size()) != blocks ||
      static_cast<int>(block_order.size()) != blocks) {
    return Status::InvalidArgument("normal equations: sizes, neighbours and order disagree");
  }
  for (int size : tangent_sizes) {
    if (size < 1 || size > kMaxVertexAmbientSize)
      return Status::InvalidArgument("normal equations: a block of " + std::to_string(size) +
                                     " scalars");
  }
  tangent_sizes_ = tangent_sizes;
  offsets_.assign(blocks + 1, 0);
  for (int b = 0; b < blocks; ++b) offsets_[b + 1] = offsets_[b] + tangent_sizes[b];
  size_ = offsets_[blocks];
  offsets_.pop_back();

  below_.assign(blocks, {});
  for (int i = 0; i < blocks; ++i) {
    for (int n : neighbours[i]) {
      if (n < 0 || n >= blocks)
        return Status::InvalidArgument("normal equations: a neighbour out of range");
      if (n > i) below_[i].push_back(n);
      if (n < i) below_[n].push_back(i);
    }
  }
  pairs_.clear();
  diagonal_slots_.assign(blocks, -1);
  below_slots_.assign(blocks, {});
  for (int j = 0; j < blocks; ++j) {
    std::vector<int>& rows = below_[j];
    std::sort(rows.begin(), rows.end());
    rows.erase(std::unique(rows.begin(), rows.end()), rows.end());
    diagonal_slots_[j] = static_cast<int>(pairs_.size());
    pairs_.push_back({j, j, -1});
    int prefix = 0;
    for (int i : rows) {
      below_slots_[j].push_back(static_cast<int>(pairs_.size()));
      pairs_.push_back({i, j, prefix});
      prefix += tangent_sizes[i];
    }
  }

  // Column k of block j: the diagonal block's rows k.. t_j - 1, then each row block's rows.
  column_starts_.assign(size_ + 1, 0);
  rows_.clear();
  for (int j = 0; j < blocks; ++j) {
    for (int k = 0; k < tangent_sizes[j]; ++k) {
      column_starts_[offsets_[j] + k] = static_cast<int>(rows_.size());
      for (int r = k; r < tangent_sizes[j]; ++r) rows_.push_back(offsets_[j] + r);
      for (int i : below_[j]) {
        for (int r = 0; r < tangent_sizes[i]; ++r) rows_.push_back(offsets_[i] + r);
      }
    }
  }
  column_starts_[size_] = static_cast<int>(rows_.size());
  values_.assign(rows_.size(), 0.0);
  damped_.assign(rows_.size(), 0.0);

  std::vector<char> seen(blocks, 0);
  std::vector<int> permutation;
  permutation.reserve(size_);
  for (int b : block_order) {
    if (b < 0 || b >= blocks || seen[b])
      return Status::InvalidArgument("normal equations: the order is not a permutation");
    seen[b] = 1;
    for (int r = 0; r < tangent_sizes[b]; ++r) permutation.push_back(offsets_[b] + r);
  }

  cholmod_common* c = &cholmod_->common;
  cholmod_->Free();
  cholmod_->factorized = false;
  UseGivenOrderLLt(c);
  cholmod_sparse pattern =
      LowerTriangleView(size_, rows_.size(), column_starts_.data(), rows_.data(), nullptr);
  cholmod_->factor = cholmod_analyze_p(&pattern, permutation.data(), nullptr, 0, c);
  if (cholmod_->factor == nullptr) {
    return Status::Internal("CHOLMOD: analysis failed (status " + std::to_string(c->status) + ")");
  }
  cholmod_->factor_nonzeros = c->lnz;
  return Status::Ok();
}

int BlockNormalEquations::Slot(int i, int j) const {
  if (i < j || j < 0 || i >= static_cast<int>(below_.size())) return -1;
  if (i == j) return diagonal_slots_[j];
  const std::vector<int>& rows = below_[j];
  const auto it = std::lower_bound(rows.begin(), rows.end(), i);
  if (it == rows.end() || *it != i) return -1;
  return below_slots_[j][it - rows.begin()];
}

void BlockNormalEquations::SetZero() { std::fill(values_.begin(), values_.end(), 0.0); }

void BlockNormalEquations::AddBlock(int slot, int rows, const double* a, const double* b) {
  using RowMajor = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
  const Pair& pair = pairs_[slot];
  const int ti = tangent_sizes_[pair.row_block];
  const int tj = tangent_sizes_[pair.col_block];
  const Eigen::Map<const RowMajor> ja(a, rows, ti);
  const Eigen::Map<const RowMajor> jb(b, rows, tj);
  // Tangent sizes are at most a variable's ambient size (kMaxVertexAmbientSize): no heap.
  const Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, kMaxVertexAmbientSize,
                      kMaxVertexAmbientSize>
      product = ja.transpose() * jb;
  const int col0 = offsets_[pair.col_block];
  for (int k = 0; k < tj; ++k) {
    double* column = values_.data() + column_starts_[col0 + k];
    if (pair.prefix < 0) {
      for (int r = k; r < ti; ++r) column[r - k] += product(r, k);
    } else {
      column += (tj - k) + pair.prefix;
      for (int r = 0; r < ti; ++r) column[r] += product(r, k);
    }
  }
}

Status BlockNormalEquations::Factorize(const Eigen::VectorXd& damping) {
  if (cholmod_->factor == nullptr)
    return Status::FailedPrecondition("normal equations: Factorize before Analyze");
  if (damping.size() != size_)
    return Status::InvalidArgument("normal equations: damping of the wrong size");
  std::copy(values_.begin(), values_.end(), damped_.begin());
  for (int k = 0; k < size_; ++k) damped_[column_starts_[k]] += damping[k];
  cholmod_sparse matrix =
      LowerTriangleView(size_, rows_.size(), column_starts_.data(), rows_.data(), damped_.data());
  cholmod_common* c = &cholmod_->common;
  cholmod_->factorized = false;
  const int ok = cholmod_factorize(&matrix, cholmod_->factor, c);
  if (c->status == CHOLMOD_NOT_POSDEF) {
    return Status::FailedPrecondition("normal equations: not positive definite (column " +
                                      std::to_string(cholmod_->factor->minor) + ")");
  }
  if (!ok || c->status != CHOLMOD_OK) {
    return Status::Internal("CHOLMOD: factorization failed (status " + std::to_string(c->status) +
                            ")");
  }
  cholmod_->factorized = true;
  return Status::Ok();
}

Status BlockNormalEquations::Solve(const Eigen::VectorXd& b, Eigen::VectorXd* x) const {
  if (!cholmod_->factorized)
    return Status::FailedPrecondition("normal equations: Solve without a factorization");
  if (b.size() != size_)
    return Status::InvalidArgument("normal equations: right-hand side of the wrong size");
  Eigen::MatrixXd solution;
  CAIRN_RETURN_IF_ERROR(cholmod_->Solve(b, &solution));
  *x = solution.col(0);
  return Status::Ok();
}

void BlockNormalEquations::Multiply(const Eigen::VectorXd& x, Eigen::VectorXd* y) const {
  y->setZero(size_);
  for (int column = 0; column < size_; ++column) {
    for (int k = column_starts_[column]; k < column_starts_[column + 1]; ++k) {
      const int row = rows_[k];
      (*y)[row] += values_[k] * x[column];
      if (row != column) (*y)[column] += values_[k] * x[row];
    }
  }
}

double BlockNormalEquations::factor_nonzeros() const { return cholmod_->factor_nonzeros; }

}  // namespace cairn::internal
