#ifndef CAIRN_SOLVERS_BLOCK_SPARSE_CHOLESKY_H_
#define CAIRN_SOLVERS_BLOCK_SPARSE_CHOLESKY_H_

#include <utility>
#include <vector>

#include <Eigen/Core>

#include "cairn/core/status.h"
#include "cairn/solvers/fill_reducing_ordering.h"

namespace cairn {
namespace internal {

// Cholesky factorization A = P^T L L^T P of a symmetric positive-definite matrix made of small
// dense blocks (one block row and column per vertex, one off-diagonal block per pair of
// vertices sharing a factor), and its selected inverse: the blocks of A^-1 on the pattern of L,
// which include every diagonal block and every block of A (Takahashi's recursion; Takahashi,
// Fagan and Chen 1973). Computing them costs about one more factorization, where inverting
// column by column costs one solve per scalar column.
//
// Use: Analyze once per structure, then SetZero / Add... / Factorize per value set.
class BlockSparseCholesky {
 public:
  // `block_sizes[i]` is the size of block i (> 0); `adjacency[i]` lists the blocks j with a
  // nonzero A_ij (symmetric; i itself and repeats are ignored). Chooses the elimination order
  // (fill_reducing_ordering.h) and the symbolic factor.
  Status Analyze(const std::vector<int>& block_sizes,
                 const std::vector<std::vector<int>>& adjacency,
                 OrderingMethod method = OrderingMethod::kAuto);

  // A = 0 on the analyzed pattern.
  void SetZero();
  // A_ij += value (and A_ji += value^T). (i, j) must be on the factor's pattern: a diagonal
  // block, a pair given to Analyze, or a fill-in pair; otherwise InvalidArgument and A is
  // unchanged.
  Status AddBlock(int i, int j, const Eigen::Ref<const Eigen::MatrixXd>& value);

  // Factorizes the current A. FailedPrecondition when A is not positive definite (numerically:
  // a pivot block that is not, or whose smallest pivot is below `relative_pivot_tolerance`
  // times its block's largest diagonal entry of A).
  Status Factorize(double relative_pivot_tolerance = 1e-14);

  // After Factorize: log det A = 2 sum log diag(L).
  double LogDeterminant() const { return log_determinant_; }

  // After Factorize: A^-1's blocks on the pattern of L.
  void ComputeSelectedInverse();
  // (A^-1)_ij. Diagonal blocks and pairs on L's pattern come from the selected inverse (call
  // ComputeSelectedInverse first); other pairs from block solves with the factor.
  Eigen::MatrixXd InverseBlock(int i, int j) const;

  // Whether blocks i and j share a block of L (so (A^-1)_ij comes from the selected inverse).
  bool OnPattern(int i, int j) const;

  // x = A^-1 b, b of size Dimension().
  Eigen::VectorXd Solve(const Eigen::VectorXd& b) const;
  // Y^T Y for Y = L^-1 P B, where B (Dimension() x k) is zero but in the blocks `rhs` (original
  // block index, block size x k; repeats add up): B^T A^-1 B, from a forward solve that visits
  // only the elimination-tree paths from those blocks to the root.
  Eigen::MatrixXd ForwardSolveGram(const std::vector<std::pair<int, Eigen::MatrixXd>>& rhs) const;

  int NumBlocks() const { return static_cast<int>(block_sizes_.size()); }
  int Dimension() const { return dimension_; }
  const EliminationOrder& order() const { return order_; }
  // Stored scalars of L (diagonal blocks' lower triangles counted whole).
  long FactorEntries() const;

 private:
  // One column of blocks of L (or of the selected inverse Z), in elimination numbering:
  // the diagonal block's `size` rows, then the blocks of `rows` (ascending), stacked.
  struct Column {
    std::vector<int> rows;         // block rows below the diagonal, elimination numbering
    std::vector<int> row_offsets;  // scalar offset of each row block in `panel`
    Eigen::MatrixXd panel;         // (size + sum of row sizes) x size
    Eigen::MatrixXd inverse;       // the same shape, Z's blocks (after ComputeSelectedInverse)
  };
  // The scalar offset of row block `row` within column `column`'s panel (row on its pattern).
  int OffsetIn(const Column& column, int column_index, int row) const;
  void EliminateColumn(int j);
  void InvertColumn(int j);

  std::vector<int> block_sizes_;        // by original index
  std::vector<int> position_;           // original index -> elimination position
  std::vector<int> scalar_offsets_;     // original index -> offset in the scalar vector
  EliminationOrder order_;              // elimination position -> original index
  std::vector<Column> columns_;         // by elimination position
  std::vector<double> diagonal_scale_;  // largest |A_ii| diagonal entry per position
  int dimension_ = 0;
  double log_determinant_ = 0.0;
  bool inverse_ready_ = false;
};

}  // namespace internal
}  // namespace cairn

#endif  // CAIRN_SOLVERS_BLOCK_SPARSE_CHOLESKY_H_
