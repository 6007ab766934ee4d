// DynamicCholesky (solvers/dynamic_cholesky.h): each modification of a factorization solves
// as a fresh factorization of the modified matrix does.
#include "cairn/solvers/dynamic_cholesky.h"

#include <random>
#include <vector>

#include <Eigen/Dense>
#include <Eigen/SparseCore>

#include "gtest/gtest.h"

namespace cairn::internal {
namespace {

// A random sparse symmetric positive definite matrix: a chain plus random couplings, diagonally
// dominant.
Eigen::MatrixXd RandomSpd(int n, std::mt19937* rng) {
  std::uniform_real_distribution<double> value(-1.0, 1.0);
  std::uniform_int_distribution<int> index(0, n - 1);
  Eigen::MatrixXd a = Eigen::MatrixXd::Zero(n, n);
  for (int i = 0; i + 1 < n; ++i) a(i, i + 1) = a(i + 1, i) = value(*rng);
  for (int k = 0; k < n / 2; ++k) {
    const int i = index(*rng), j = index(*rng);
    if (i != j) a(i, j) = a(j, i) = value(*rng);
  }
  for (int i = 0; i < n; ++i) a(i, i) = a.row(i).cwiseAbs().sum() + 1.0;
  return a;
}

Status FactorizeDense(const Eigen::MatrixXd& a, DynamicCholesky* cholesky) {
  const Eigen::MatrixXd lower_dense = a.triangularView<Eigen::Lower>();
  Eigen::SparseMatrix<double> lower = lower_dense.sparseView();
  lower.makeCompressed();
  const int n = static_cast<int>(a.rows());
  return cholesky->Factorize(
      n, std::vector<int>(lower.outerIndexPtr(), lower.outerIndexPtr() + n + 1),
      std::vector<int>(lower.innerIndexPtr(), lower.innerIndexPtr() + lower.nonZeros()),
      std::vector<double>(lower.valuePtr(), lower.valuePtr() + lower.nonZeros()));
}

void ExpectSolves(const DynamicCholesky& cholesky, const Eigen::MatrixXd& a) {
  const Eigen::VectorXd b = Eigen::VectorXd::LinSpaced(a.rows(), -1.0, 2.0);
  Eigen::MatrixXd x;
  ASSERT_TRUE(cholesky.Solve(b, &x).ok());
  EXPECT_LT((a * x - b).norm(), 1e-10 * b.norm());
}

SparseColumns Columns(const Eigen::MatrixXd& c) {
  SparseColumns columns;
  for (int j = 0; j < c.cols(); ++j) {
    for (int i = 0; i < c.rows(); ++i) {
      if (c(i, j) != 0.0) columns.Add(i, c(i, j));
    }
    columns.EndColumn();
  }
  columns.Finish();
  return columns;
}

TEST(DynamicCholeskyTest, UpdatesAndDowndatesSolveAsAFreshFactorization) {
  std::mt19937 rng(3);
  const int n = 30;
  Eigen::MatrixXd a = RandomSpd(n, &rng);
  DynamicCholesky cholesky;
  ASSERT_TRUE(FactorizeDense(a, &cholesky).ok());
  ExpectSolves(cholesky, a);
  Eigen::MatrixXd c = Eigen::MatrixXd::Zero(n, 3);
  c(2, 0) = 1.5, c(17, 0) = -0.5, c(5, 1) = 2.0, c(29, 2) = 0.7, c(0, 2) = 0.3;
  ASSERT_TRUE(cholesky.Modify(true, Columns(c)).ok());
  ExpectSolves(cholesky, a + c * c.transpose());
  ASSERT_TRUE(cholesky.Modify(false, Columns(c)).ok());
  ExpectSolves(cholesky, a);
  // A downdate past definiteness fails and says so.
  Eigen::MatrixXd big = Eigen::MatrixXd::Zero(n, 1);
  big(4, 0) = 1e3;
  EXPECT_EQ(cholesky.Modify(false, Columns(big)).code(), Status::Code::kFailedPrecondition);
  EXPECT_FALSE(cholesky.factorized());
}

TEST(DynamicCholeskyTest, AddedRowsSolveAsAFreshFactorization) {
  std::mt19937 rng(5);
  const int n = 20, used = 14;
  const Eigen::MatrixXd full = RandomSpd(n, &rng);
  // The first `used` scalars in use, the rest free identity slots.
  Eigen::MatrixXd a = Eigen::MatrixXd::Identity(n, n);
  a.topLeftCorner(used, used) = full.topLeftCorner(used, used);
  DynamicCholesky cholesky;
  ASSERT_TRUE(FactorizeDense(a, &cholesky).ok());
  for (int k = used; k < n; ++k) {
    SparseColumns row;
    for (int i = 0; i <= k; ++i) {
      if (full(i, k) != 0.0) row.Add(i, full(i, k));
    }
    row.EndColumn();
    row.Finish();
    ASSERT_TRUE(cholesky.AddRow(k, row).ok());
    a.row(k).head(k + 1) = full.row(k).head(k + 1);
    a.col(k).head(k + 1) = full.col(k).head(k + 1);
    ExpectSolves(cholesky, a);
  }
}

TEST(DynamicCholeskyTest, PartialRefactorizationSolvesAsAFreshFactorization) {
  std::mt19937 rng(7);
  const int n = 40, first = 25;
  Eigen::MatrixXd a = RandomSpd(n, &rng);
  DynamicCholesky cholesky;
  ASSERT_TRUE(FactorizeDense(a, &cholesky).ok());
  // New values in the rows and columns from `first` on, the pattern unchanged.
  for (int i = 0; i < n; ++i) {
    for (int j = std::max(i, first); j < n; ++j) {
      if (a(i, j) != 0.0 && i != j) a(i, j) = a(j, i) = 0.5 * a(i, j);
    }
  }
  for (int j = first; j < n; ++j) a(j, j) += 2.0;
  SparseColumns upper;
  for (int j = 0; j < n; ++j) {
    for (int i = 0; j >= first && i <= j; ++i) {
      if (a(i, j) != 0.0) upper.Add(i, a(i, j));
    }
    upper.EndColumn();
  }
  upper.Finish();
  ASSERT_TRUE(cholesky.RefactorizeFrom(first, upper).ok());
  ExpectSolves(cholesky, a);
}

TEST(DynamicCholeskyTest, ASingularMatrixIsRefused) {
  Eigen::MatrixXd a(3, 3);
  a << 1, 1, 0, 1, 1, 0, 0, 0, 2;  // rank 2
  DynamicCholesky cholesky;
  EXPECT_EQ(FactorizeDense(a, &cholesky).code(), Status::Code::kFailedPrecondition);
  EXPECT_FALSE(cholesky.factorized());
  // Scale does not matter: a well-posed matrix of tiny entries factorizes.
  DynamicCholesky tiny;
  EXPECT_TRUE(FactorizeDense(Eigen::MatrixXd::Identity(3, 3) * 1e-20, &tiny).ok());
}

}  // namespace
}  // namespace cairn::internal
