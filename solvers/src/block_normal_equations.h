#ifndef CAIRN_SOLVERS_SRC_BLOCK_NORMAL_EQUATIONS_H_
#define CAIRN_SOLVERS_SRC_BLOCK_NORMAL_EQUATIONS_H_

#include <memory>
#include <vector>

#include <Eigen/Core>

#include "cairn/core/status.h"

namespace cairn::internal {

// The normal equations H x = b of a block-sparse least-squares problem with a fixed block
// pattern: H's lower triangle in compressed columns (CHOLMOD's layout), analyzed once in a given
// elimination order and refactorized numerically as often as its values change. Block i has
// tangent_sizes[i] scalars; H(i, j) for i > j exists where `neighbours` says so.
class BlockNormalEquations {
 public:
  BlockNormalEquations();
  ~BlockNormalEquations();  // not copyable: it owns a CHOLMOD factor

  // `neighbours[i]`: the blocks sharing a term with block i (either direction; repeats and i
  // itself are ignored). `block_order`: the elimination order of the blocks (a permutation).
  // Block sizes are 1..kMaxVertexAmbientSize. Builds the pattern and CHOLMOD's symbolic
  // factorization.
  Status Analyze(const std::vector<int>& tangent_sizes,
                 const std::vector<std::vector<int>>& neighbours,
                 const std::vector<int>& block_order);

  int size() const { return size_; }  // scalars
  int offset(int block) const { return offsets_[block]; }
  // The slot of H(i, j), i >= j (a pair of the pattern), for AddBlock; -1 when not in it.
  int Slot(int i, int j) const;

  // H's values, zeroed; then add J_i^T J_j into slot (i, j) with AddBlock.
  void SetZero();
  // H(i, j) += a^T b for a (rows x t_i) and b (rows x t_j), both row-major; on the diagonal
  // slot (i == j) a and b are the same Jacobian and only the lower triangle is kept.
  void AddBlock(int slot, int rows, const double* a, const double* b);
  // H's diagonal (scalar k).
  double Diagonal(int k) const { return values_[column_starts_[k]]; }

  // y = H x (H's values, without damping).
  void Multiply(const Eigen::VectorXd& x, Eigen::VectorXd* y) const;

  // Factorizes H + diag(damping) (damping: size() entries, may be all zero). Returns
  // FailedPrecondition when that matrix is not positive definite.
  Status Factorize(const Eigen::VectorXd& damping);
  // x = (H + diag(damping))^-1 b with the last successful factorization.
  Status Solve(const Eigen::VectorXd& b, Eigen::VectorXd* x) const;

  // How many nonzeros H's lower triangle and its Cholesky factor have.
  long long pattern_nonzeros() const { return static_cast<long long>(rows_.size()); }
  double factor_nonzeros() const;

 private:
  struct Pair {
    int row_block;
    int col_block;
    int prefix;  // rows of the off-diagonal blocks above it in its column; -1 on the diagonal
  };
  struct Cholmod;

  int size_ = 0;
  std::vector<int> tangent_sizes_;
  std::vector<int> offsets_;
  std::vector<std::vector<int>> below_;        // per block column: the row blocks > it, sorted
  std::vector<std::vector<int>> below_slots_;  // their slots, in the same order
  std::vector<int> diagonal_slots_;
  std::vector<Pair> pairs_;
  std::vector<int> column_starts_;
  std::vector<int> rows_;
  std::vector<double> values_;
  std::vector<double> damped_;  // H + diag(damping), what CHOLMOD factorizes
  std::unique_ptr<Cholmod> cholmod_;
};

}  // namespace cairn::internal

#endif  // CAIRN_SOLVERS_SRC_BLOCK_NORMAL_EQUATIONS_H_
