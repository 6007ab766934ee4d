// SparseCholesky (Eigen's simplicial LLT) in AMD's order and in a given one: the same
// log-determinant, and half solves y = L^-1 P b with |y|^2 = b^T A^-1 b in both.
#include "cairn/solvers/sparse_cholesky.h"

#include <cmath>
#include <vector>

#include <Eigen/Cholesky>

#include "gtest/gtest.h"

namespace cairn {
namespace internal {
namespace {

// A weighted path Laplacian plus a small diagonal: AMD's elimination tree of it is n/2 deep.
Eigen::SparseMatrix<double> PathSystem(int n) {
  Eigen::MatrixXd dense = 0.01 * Eigen::MatrixXd::Identity(n, n);
  for (int i = 0; i + 1 < n; ++i) {
    const double w = 1.0 + 0.1 * (i % 7);
    dense(i, i) += w;
    dense(i + 1, i + 1) += w;
    dense(i, i + 1) -= w;
    dense(i + 1, i) -= w;
  }
  return dense.sparseView();
}

TEST(SparseCholeskyTest, GivenOrderMatchesAmd) {
  const int n = 40;
  const Eigen::SparseMatrix<double> a = PathSystem(n);
  std::vector<int> order;  // odd rows first, then even: any permutation will do
  for (int i = 1; i < n; i += 2) order.push_back(i);
  for (int i = 0; i < n; i += 2) order.push_back(i);
  SparseCholesky amd, given;
  ASSERT_TRUE(amd.Factorize(a).ok());
  ASSERT_TRUE(given.Factorize(a, order).ok());
  const Eigen::MatrixXd dense(a);
  const Eigen::LLT<Eigen::MatrixXd> llt(dense);
  const double log_det = 2.0 * llt.matrixLLT().diagonal().array().log().sum();
  EXPECT_NEAR(amd.LogDeterminant(), log_det, 1e-10 * std::abs(log_det));
  EXPECT_NEAR(given.LogDeterminant(), log_det, 1e-10 * std::abs(log_det));
  const SparseCholesky::SparseVector b = {{3, 1.0}, {30, -2.0}};
  Eigen::VectorXd dense_b = Eigen::VectorXd::Zero(n);
  dense_b(3) = 1.0;
  dense_b(30) = -2.0;
  const double expected = dense_b.dot(llt.solve(dense_b));
  for (const SparseCholesky* cholesky : {&amd, &given}) {
    Eigen::VectorXd y = Eigen::VectorXd::Zero(n);
    std::vector<int> pattern;
    cholesky->HalfSolve(b, &y, &pattern);
    EXPECT_NEAR(y.squaredNorm(), expected, 1e-10 * expected);
  }
  EXPECT_EQ(given.Factorize(a, {0, 1}).code(), Status::Code::kInvalidArgument);
  std::vector<int> repeated = order;
  repeated[1] = repeated[0];
  EXPECT_EQ(given.Factorize(a, repeated).code(), Status::Code::kInvalidArgument);
}

}  // namespace
}  // namespace internal
}  // namespace cairn
