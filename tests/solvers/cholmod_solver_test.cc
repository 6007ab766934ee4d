// CholmodSolver against Eigen's dense LLT on a random sparse positive-definite system, in a
// block order expanded to scalars, and its refusals.
#include "cairn/solvers/cholmod_solver.h"

#include <cmath>
#include <iterator>
#include <random>

#include <Eigen/Cholesky>

#include "gtest/gtest.h"

namespace cairn {
namespace internal {
namespace {

// J^T J + I/10 of a random sparse J: 30 blocks of 3 scalars, a chain plus a few chords.
Eigen::SparseMatrix<double> RandomSystem() {
  std::mt19937 random(7);
  std::normal_distribution<double> normal;
  Eigen::MatrixXd dense = 0.1 * Eigen::MatrixXd::Identity(90, 90);
  for (int k = 0; k < 40; ++k) {
    const int a = k % 30, b = k < 29 ? k + 1 : (7 * k) % 30;
    if (a == b) continue;
    Eigen::MatrixXd j = Eigen::MatrixXd::Zero(3, 90);
    for (int r = 0; r < 3; ++r) {
      for (int c = 0; c < 3; ++c) {
        j(r, 3 * a + c) = normal(random);
        j(r, 3 * b + c) = normal(random);
      }
    }
    dense += j.transpose() * j;
  }
  return dense.sparseView();
}

TEST(CholmodSolverTest, SolvesInAGivenBlockOrder) {
  const Eigen::SparseMatrix<double> a = RandomSystem();
  std::vector<int> blocks(30);
  for (int k = 0; k < 30; ++k) blocks[k] = (k * 11) % 30;  // a scrambled order
  const std::vector<int> order = ExpandBlockOrder(blocks, 3);
  ASSERT_EQ(order.size(), 90u);
  EXPECT_EQ(order[3], 33);  // block 11's first scalar
  CholmodSolver solver;
  ASSERT_TRUE(solver.Factorize(a, order).ok());
  Eigen::MatrixXd b(90, 2);
  b.col(0) = Eigen::VectorXd::LinSpaced(90, -1.0, 1.0);
  b.col(1) = Eigen::VectorXd::Ones(90);
  Eigen::MatrixXd x;
  ASSERT_TRUE(solver.Solve(b, &x).ok());
  const Eigen::MatrixXd expected = Eigen::MatrixXd(a).llt().solve(b);
  EXPECT_LT((x - expected).norm(), 1e-10 * expected.norm());
}

// A second matrix of the same pattern reuses the first's analysis; a new pattern or order gets
// its own. Every solve matches the dense one.
TEST(CholmodSolverTest, RefactorizesSamePatternAndReanalyzesANewOne) {
  const Eigen::SparseMatrix<double> a = RandomSystem();
  Eigen::SparseMatrix<double> same_pattern = a;
  for (int k = 0; k < same_pattern.outerSize(); ++k) {
    for (Eigen::SparseMatrix<double>::InnerIterator it(same_pattern, k); it; ++it) {
      it.valueRef() *= it.row() == it.col() ? 3.0 : 0.5;  // still positive definite
    }
  }
  Eigen::MatrixXd dense_chain = Eigen::MatrixXd(a).diagonal().asDiagonal();
  for (int k = 0; k + 1 < 90; ++k) dense_chain(k, k + 1) = dense_chain(k + 1, k) = 0.01;
  const Eigen::SparseMatrix<double> other_pattern = dense_chain.sparseView();
  std::vector<int> natural(90), reversed(90);
  for (int k = 0; k < 90; ++k) natural[k] = k, reversed[k] = 89 - k;
  const Eigen::MatrixXd b = Eigen::VectorXd::LinSpaced(90, -1.0, 1.0);
  CholmodSolver solver;
  const struct {
    const Eigen::SparseMatrix<double>* matrix;
    const std::vector<int>* order;
    int analyses;  // after the step
  } steps[] = {{&a, &natural, 1},
               {&same_pattern, &natural, 1},
               {&other_pattern, &natural, 2},
               {&a, &reversed, 3},
               {&a, &reversed, 3}};
  for (size_t step = 0; step < std::size(steps); ++step) {
    SCOPED_TRACE(step);
    ASSERT_TRUE(solver.Factorize(*steps[step].matrix, *steps[step].order).ok());
    EXPECT_EQ(solver.analyses(), steps[step].analyses);
    Eigen::MatrixXd x;
    ASSERT_TRUE(solver.Solve(b, &x).ok());
    const Eigen::MatrixXd expected = Eigen::MatrixXd(*steps[step].matrix).llt().solve(b);
    EXPECT_LT((x - expected).norm(), 1e-10 * expected.norm());
  }
}

// log det from the factor, simplicial (the sparse system) and supernodal (a dense 400 x 400,
// about 270 flops per nonzero: past the switch at 150), against the dense LLT.
TEST(CholmodSolverTest, LogDeterminantOfBothFactorKinds) {
  std::mt19937 random(3);
  std::normal_distribution<double> normal;
  Eigen::MatrixXd j(500, 400);
  for (int r = 0; r < 500; ++r) {
    for (int c = 0; c < 400; ++c) j(r, c) = normal(random);
  }
  const Eigen::MatrixXd dense = j.transpose() * j + Eigen::MatrixXd::Identity(400, 400);
  for (const Eigen::SparseMatrix<double>& a :
       {RandomSystem(), Eigen::SparseMatrix<double>(dense.sparseView())}) {
    std::vector<int> order(a.rows());
    for (int k = 0; k < a.rows(); ++k) order[k] = static_cast<int>(a.rows()) - 1 - k;
    CholmodSolver solver;
    ASSERT_TRUE(solver.Factorize(a, order).ok());
    const Eigen::LLT<Eigen::MatrixXd> llt{Eigen::MatrixXd(a)};
    const double log_det = 2.0 * llt.matrixLLT().diagonal().array().log().sum();
    EXPECT_NEAR(solver.LogDeterminant(), log_det, 1e-10 * std::abs(log_det)) << a.rows();
  }
}

TEST(CholmodSolverTest, RefusesWhatItCannotFactorize) {
  CholmodSolver solver;
  Eigen::MatrixXd x;
  EXPECT_EQ(solver.Solve(Eigen::VectorXd::Ones(3), &x).code(), Status::Code::kFailedPrecondition);
  Eigen::MatrixXd indefinite = Eigen::MatrixXd::Identity(3, 3);
  indefinite(2, 2) = -1.0;
  EXPECT_EQ(solver.Factorize(indefinite.sparseView(), {0, 1, 2}).code(),
            Status::Code::kFailedPrecondition);
  const Eigen::SparseMatrix<double> identity =
      Eigen::MatrixXd(Eigen::MatrixXd::Identity(3, 3)).sparseView();
  EXPECT_EQ(solver.Factorize(identity, {0, 1}).code(), Status::Code::kInvalidArgument);
  EXPECT_EQ(solver.Factorize(identity, {0, 1, 1}).code(), Status::Code::kInvalidArgument);
  ASSERT_TRUE(solver.Factorize(identity, {2, 0, 1}).ok());
  EXPECT_EQ(solver.Solve(Eigen::VectorXd::Ones(4), &x).code(), Status::Code::kInvalidArgument);
}

}  // namespace
}  // namespace internal
}  // namespace cairn
