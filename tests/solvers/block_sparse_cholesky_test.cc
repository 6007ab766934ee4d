// The block sparse Cholesky factorization and its selected inverse against dense Eigen on
// random block-sparse positive-definite matrices (mixed block sizes, AMD and nested-dissection
// orders), and its refusals.
#include "cairn/solvers/block_sparse_cholesky.h"

#include <algorithm>
#include <cmath>
#include <random>
#include <set>

#include <Eigen/Cholesky>
#include <Eigen/SparseCore>

#include "gtest/gtest.h"

namespace cairn {
namespace internal {
namespace {

// A random symmetric positive-definite matrix on the block structure of a ring of `n` blocks
// with `chords` extra random pairs, held both dense and in the factorization.
struct RandomSystem {
  std::vector<int> sizes;
  std::vector<std::vector<int>> adjacency;
  std::vector<int> offsets;
  Eigen::SparseMatrix<double> sparse;
  Eigen::MatrixXd dense;  // the same, dense (small systems only)
};

RandomSystem MakeSystem(int n, int chords, unsigned seed) {
  std::mt19937 random(seed);
  RandomSystem system;
  const int choices[3] = {2, 3, 6};
  std::uniform_int_distribution<int> pick(0, 2), node(0, n - 1);
  int dimension = 0;
  for (int i = 0; i < n; ++i) {
    system.sizes.push_back(choices[pick(random)]);
    system.offsets.push_back(dimension);
    dimension += system.sizes.back();
  }
  std::set<std::pair<int, int>> pairs;
  for (int i = 0; i + 1 < n; ++i) pairs.insert({i, i + 1});
  for (int c = 0; c < chords; ++c) {
    const int a = node(random), b = node(random);
    if (a != b) pairs.insert({std::min(a, b), std::max(a, b)});
  }
  system.adjacency.assign(n, {});
  // J^T J of random "factors" on the pairs, plus a small diagonal so it is positive definite.
  std::vector<Eigen::Triplet<double>> entries;
  for (int d = 0; d < dimension; ++d) entries.emplace_back(d, d, 1e-3);
  auto add = [&](int row, int col, const Eigen::MatrixXd& block) {
    for (int r = 0; r < block.rows(); ++r) {
      for (int c = 0; c < block.cols(); ++c) entries.emplace_back(row + r, col + c, block(r, c));
    }
  };
  std::normal_distribution<double> normal;
  for (const auto& [a, b] : pairs) {
    system.adjacency[a].push_back(b);
    system.adjacency[b].push_back(a);
    Eigen::MatrixXd jacobian(4, system.sizes[a] + system.sizes[b]);
    for (int r = 0; r < jacobian.rows(); ++r) {
      for (int c = 0; c < jacobian.cols(); ++c) jacobian(r, c) = normal(random);
    }
    const Eigen::MatrixXd h = jacobian.transpose() * jacobian;
    const int sa = system.sizes[a], sb = system.sizes[b];
    add(system.offsets[a], system.offsets[a], h.topLeftCorner(sa, sa));
    add(system.offsets[b], system.offsets[b], h.bottomRightCorner(sb, sb));
    add(system.offsets[a], system.offsets[b], h.topRightCorner(sa, sb));
    add(system.offsets[b], system.offsets[a], h.bottomLeftCorner(sb, sa));
  }
  system.sparse.resize(dimension, dimension);
  system.sparse.setFromTriplets(entries.begin(), entries.end());
  if (dimension <= 1000) system.dense = Eigen::MatrixXd(system.sparse);
  return system;
}

Eigen::MatrixXd Block(const RandomSystem& system, int i, int j) {
  return Eigen::MatrixXd(
      system.sparse.block(system.offsets[i], system.offsets[j], system.sizes[i], system.sizes[j]));
}

void Load(const RandomSystem& system, BlockSparseCholesky* cholesky,
          OrderingMethod method = OrderingMethod::kAuto) {
  ASSERT_TRUE(cholesky->Analyze(system.sizes, system.adjacency, method).ok());
  cholesky->SetZero();
  const int n = static_cast<int>(system.sizes.size());
  for (int i = 0; i < n; ++i) {
    ASSERT_TRUE(cholesky->AddBlock(i, i, Block(system, i, i)).ok());
    for (int j : system.adjacency[i]) {
      if (j < i) {
        ASSERT_TRUE(cholesky->AddBlock(i, j, Block(system, i, j)).ok());
      }
    }
  }
}

void ExpectMatchesDense(const RandomSystem& system, BlockSparseCholesky* cholesky) {
  ASSERT_TRUE(cholesky->Factorize().ok());
  const Eigen::MatrixXd inverse =
      system.dense.llt().solve(Eigen::MatrixXd::Identity(system.dense.rows(), system.dense.cols()));
  const Eigen::VectorXd b = Eigen::VectorXd::LinSpaced(system.dense.rows(), -1.0, 2.0);
  const Eigen::VectorXd x = cholesky->Solve(b);
  EXPECT_LT((system.dense * x - b).norm(), 1e-8 * b.norm());

  cholesky->ComputeSelectedInverse();
  const int n = static_cast<int>(system.sizes.size());
  const double scale = inverse.cwiseAbs().maxCoeff();
  auto expect_block = [&](int i, int j) {
    const Eigen::MatrixXd expected =
        inverse.block(system.offsets[i], system.offsets[j], system.sizes[i], system.sizes[j]);
    const Eigen::MatrixXd actual = cholesky->InverseBlock(i, j);
    ASSERT_EQ(actual.rows(), expected.rows());
    ASSERT_EQ(actual.cols(), expected.cols());
    EXPECT_LT((actual - expected).cwiseAbs().maxCoeff(), 1e-9 * scale)
        << "block (" << i << ", " << j << ")";
  };
  for (int i = 0; i < n; ++i) {
    expect_block(i, i);
    for (int j : system.adjacency[i]) expect_block(i, j);
  }
  // Far apart on the ring: answered from the pattern or, off it, by solves.
  expect_block(0, n / 2);
  expect_block(n / 2, 0);
}

TEST(BlockSparseCholeskyTest, BlocksOffThePatternComeFromSolves) {
  // A chain has no fill under AMD: its ends share no block of L.
  const RandomSystem system = MakeSystem(12, 0, 4);
  BlockSparseCholesky cholesky;
  Load(system, &cholesky);
  ASSERT_FALSE(cholesky.OnPattern(0, 11));
  ASSERT_TRUE(cholesky.OnPattern(0, 1));
  ExpectMatchesDense(system, &cholesky);
  const Eigen::MatrixXd inverse =
      system.dense.llt().solve(Eigen::MatrixXd::Identity(system.dense.rows(), system.dense.cols()));
  const Eigen::MatrixXd expected =
      inverse.block(system.offsets[0], system.offsets[11], system.sizes[0], system.sizes[11]);
  EXPECT_LT((cholesky.InverseBlock(0, 11) - expected).cwiseAbs().maxCoeff(),
            1e-9 * inverse.cwiseAbs().maxCoeff());
}

// B^T A^-1 B from the forward solve along the elimination tree equals the dense product, for
// B on two blocks (one of them twice, which adds up) and on one.
TEST(BlockSparseCholeskyTest, ForwardSolveGramIsBTransposeAInverseB) {
  const RandomSystem system = MakeSystem(40, 15, 9);
  BlockSparseCholesky cholesky;
  Load(system, &cholesky);
  ASSERT_TRUE(cholesky.Factorize().ok());
  const Eigen::MatrixXd inverse =
      system.dense.llt().solve(Eigen::MatrixXd::Identity(system.dense.rows(), system.dense.cols()));
  std::mt19937 random(3);
  std::normal_distribution<double> normal;
  const auto random_matrix = [&](int rows, int cols) {
    Eigen::MatrixXd m(rows, cols);
    for (int r = 0; r < rows; ++r) {
      for (int c = 0; c < cols; ++c) m(r, c) = normal(random);
    }
    return m;
  };
  const int k = 3;
  for (const std::vector<int>& blocks : std::vector<std::vector<int>>{{5, 31, 5}, {17}}) {
    std::vector<std::pair<int, Eigen::MatrixXd>> rhs;
    Eigen::MatrixXd dense_b = Eigen::MatrixXd::Zero(system.dense.rows(), k);
    for (int block : blocks) {
      rhs.emplace_back(block, random_matrix(system.sizes[block], k));
      dense_b.middleRows(system.offsets[block], system.sizes[block]) += rhs.back().second;
    }
    const Eigen::MatrixXd expected = dense_b.transpose() * inverse * dense_b;
    const Eigen::MatrixXd actual = cholesky.ForwardSolveGram(rhs);
    EXPECT_LT((actual - expected).cwiseAbs().maxCoeff(), 1e-9 * expected.cwiseAbs().maxCoeff());
  }
  EXPECT_EQ(cholesky.ForwardSolveGram({}).size(), 0);
}

TEST(BlockSparseCholeskyTest, SmallSystemMatchesDenseWithAmd) {
  const RandomSystem system = MakeSystem(40, 15, 1);
  BlockSparseCholesky cholesky;
  Load(system, &cholesky);
  EXPECT_EQ(cholesky.order().method, "amd");
  EXPECT_EQ(cholesky.Dimension(), static_cast<int>(system.dense.rows()));
  ExpectMatchesDense(system, &cholesky);
  const Eigen::LLT<Eigen::MatrixXd> dense(system.dense);
  const double log_det = 2.0 * dense.matrixLLT().diagonal().array().log().sum();
  EXPECT_NEAR(cholesky.LogDeterminant(), log_det, 1e-10 * std::abs(log_det));
}

TEST(BlockSparseCholeskyTest, NestedDissectionOrderSolves) {
  // A ring of 2,000 blocks with chords in a nested-dissection order. Too large for a dense
  // reference: the solve is checked by its residual, selected-inverse blocks against columns of
  // A^-1 from solves.
  const int n = 2000;
  const RandomSystem system = MakeSystem(n, 200, 2);
  BlockSparseCholesky cholesky;
  Load(system, &cholesky, OrderingMethod::kNestedDissection);
  EXPECT_EQ(cholesky.order().method, "metis");
  std::vector<int> order = cholesky.order().order;
  std::sort(order.begin(), order.end());
  for (int k = 0; k < static_cast<int>(order.size()); ++k) ASSERT_EQ(order[k], k);
  EXPECT_GT(cholesky.order().flops, 0.0);
  ASSERT_TRUE(cholesky.Factorize().ok());
  const Eigen::VectorXd b = Eigen::VectorXd::LinSpaced(system.sparse.rows(), -1.0, 2.0);
  EXPECT_LT((system.sparse * cholesky.Solve(b) - b).norm(), 1e-8 * b.norm());
  cholesky.ComputeSelectedInverse();
  for (int i : {0, 7, 500, n - 1}) {
    Eigen::VectorXd unit = Eigen::VectorXd::Zero(system.sparse.rows());
    for (int c = 0; c < system.sizes[i]; ++c) {
      unit[system.offsets[i] + c] = 1.0;
      const Eigen::VectorXd column = cholesky.Solve(unit);
      unit[system.offsets[i] + c] = 0.0;
      std::vector<int> blocks = system.adjacency[i];
      blocks.push_back(i);
      for (int j : blocks) {
        const Eigen::VectorXd expected = column.segment(system.offsets[j], system.sizes[j]);
        EXPECT_LT((cholesky.InverseBlock(j, i).col(c) - expected).norm(),
                  1e-9 * (1.0 + expected.norm()))
            << "block (" << j << ", " << i << ")";
      }
    }
  }
}

TEST(EliminationOrderTest, NestedDissectionIsTriedWhereItCanPay) {
  // AMD's estimated factorization time against twice the partitioning's estimate.
  EXPECT_FALSE(NestedDissectionPays(3.34e6, 10000, 3.0));  // city10000-like: 45 ms vs 100 ms
  EXPECT_TRUE(NestedDissectionPays(4.61e8, 100000, 3.0));  // 100k Manhattan: 6.2 s vs 1 s
  EXPECT_TRUE(NestedDissectionPays(1.81e6, 2500, 6.0));    // sphere2500: 0.2 s vs 25 ms
  EliminationOrder order;
  ASSERT_TRUE(ChooseEliminationOrder({{1}, {0, 2}, {1}}, 3.0, &order).ok());
  EXPECT_EQ(order.method, "amd");
  std::vector<int> sorted = order.order;
  std::sort(sorted.begin(), sorted.end());
  EXPECT_EQ(sorted, (std::vector<int>{0, 1, 2}));
  ASSERT_TRUE(ChooseEliminationOrder({{}}, 3.0, &order).ok());
  EXPECT_EQ(order.method, "natural");
  EXPECT_EQ(ChooseEliminationOrder({{1}, {3}}, 3.0, &order).code(), Status::Code::kInvalidArgument);
}

TEST(BlockSparseCholeskyTest, RefactorizesNewValuesOnTheSameStructure) {
  RandomSystem system = MakeSystem(30, 10, 3);
  BlockSparseCholesky cholesky;
  Load(system, &cholesky);
  ASSERT_TRUE(cholesky.Factorize().ok());
  system.sparse *= 3.0;
  system.dense *= 3.0;
  cholesky.SetZero();
  for (int i = 0; i < 30; ++i) {
    ASSERT_TRUE(cholesky.AddBlock(i, i, Block(system, i, i)).ok());
    for (int j : system.adjacency[i]) {
      if (j < i) {
        ASSERT_TRUE(cholesky.AddBlock(j, i, Block(system, j, i)).ok());  // the transposed side
      }
    }
  }
  ExpectMatchesDense(system, &cholesky);
}

TEST(BlockSparseCholeskyTest, RefusesSingularMatricesAndBadBlocks) {
  BlockSparseCholesky cholesky;
  ASSERT_TRUE(cholesky.Analyze({2, 2, 2}, {{1}, {0, 2}, {1}}).ok());
  cholesky.SetZero();
  // A chain's J^T J without a gauge: singular along the common translation.
  const Eigen::Matrix2d identity = Eigen::Matrix2d::Identity();
  ASSERT_TRUE(cholesky.AddBlock(0, 0, identity).ok());
  ASSERT_TRUE(cholesky.AddBlock(1, 1, 2 * identity).ok());
  ASSERT_TRUE(cholesky.AddBlock(2, 2, identity).ok());
  ASSERT_TRUE(cholesky.AddBlock(1, 0, -identity).ok());
  ASSERT_TRUE(cholesky.AddBlock(2, 1, -identity).ok());
  const Status singular = cholesky.Factorize();
  EXPECT_EQ(singular.code(), Status::Code::kFailedPrecondition) << singular.ToString();

  EXPECT_EQ(cholesky.AddBlock(0, 2, identity).code(),
            Status::Code::kInvalidArgument);  // not neighbours
  EXPECT_EQ(cholesky.AddBlock(0, 1, Eigen::Matrix3d::Identity()).code(),
            Status::Code::kInvalidArgument);
  EXPECT_EQ(cholesky.AddBlock(0, 3, identity).code(), Status::Code::kInvalidArgument);
  EXPECT_EQ(cholesky.Analyze({2, 0}, {{1}, {0}}).code(), Status::Code::kInvalidArgument);
  EXPECT_EQ(cholesky.Analyze({2, 2}, {{1}}).code(), Status::Code::kInvalidArgument);
  EXPECT_EQ(cholesky.Analyze({2, 2}, {{5}, {0}}).code(), Status::Code::kInvalidArgument);
}

}  // namespace
}  // namespace internal
}  // namespace cairn
