// Information matrices: g2o's upper-triangle order, validation, repair, Cholesky weight.
#include "cairn/core/information.h"

#include <cmath>
#include <limits>
#include <random>

#include <Eigen/Eigenvalues>

#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "test_util.h"

namespace cairn {
namespace {

using ::testing::HasSubstr;

// A symmetric, indefinite 6x6 matrix with entries of order 100.
Eigen::MatrixXd RandomIndefinite(std::mt19937* rng) {
  Eigen::MatrixXd a(6, 6);
  for (int i = 0; i < 6; ++i) {
    for (int j = 0; j < 6; ++j) a(i, j) = testing::Uniform(rng, -1, 1);
  }
  Eigen::MatrixXd m = 100.0 * (a + a.transpose());
  m(0, 0) = -std::abs(m(0, 0)) - 1.0;  // surely indefinite
  m(1, 1) = std::abs(m(1, 1)) + 300.0;
  return m;
}

TEST(InformationTest, UpperTriangleIsRowByRow) {
  const double upper[6] = {1, 2, 3, 4, 5, 6};
  const Eigen::MatrixXd m = UpperTriangleToSymmetric(upper, 3);
  Eigen::Matrix3d expected;
  expected << 1, 2, 3,  //
      2, 4, 5,          //
      3, 5, 6;
  EXPECT_EQ(m, Eigen::MatrixXd(expected));
  double back[6];
  SymmetricToUpperTriangle(m, back);
  for (int i = 0; i < 6; ++i) EXPECT_EQ(back[i], upper[i]);
}

TEST(InformationTest, UpperTriangleRoundTrip6x6) {
  std::mt19937 rng(1);
  const Eigen::MatrixXd m = testing::RandomInformation(6, &rng);
  double upper[21];
  SymmetricToUpperTriangle(m, upper);
  EXPECT_EQ(upper[0], m(0, 0));
  EXPECT_EQ(upper[5], m(0, 5));
  EXPECT_EQ(upper[6], m(1, 1));
  EXPECT_EQ(upper[20], m(5, 5));
  EXPECT_EQ(UpperTriangleToSymmetric(upper, 6), m);
}

TEST(InformationTest, ValidateAcceptsSymmetricPositiveDefinite) {
  std::mt19937 rng(2);
  for (int n : {1, 3, 6}) {
    const Status status = ValidateInformation(testing::RandomInformation(n, &rng), n);
    EXPECT_TRUE(status.ok()) << status.ToString();
  }
}

TEST(InformationTest, ValidateRejectsBadMatrices) {
  Eigen::MatrixXd good = Eigen::MatrixXd::Identity(3, 3);
  EXPECT_FALSE(ValidateInformation(good, 6).ok());  // wrong size
  EXPECT_FALSE(ValidateInformation(Eigen::MatrixXd::Identity(3, 2), 3).ok());

  Eigen::MatrixXd nan = good;
  nan(1, 1) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THAT(ValidateInformation(nan, 3).message(), HasSubstr("finite"));
  Eigen::MatrixXd inf = good;
  inf(0, 2) = inf(2, 0) = std::numeric_limits<double>::infinity();
  EXPECT_FALSE(ValidateInformation(inf, 3).ok());

  // Entries near DBL_MAX: finite, but chi2 and the symmetrization 0.5 (A + A^T) would overflow.
  Eigen::MatrixXd huge = good;
  huge(0, 0) = 1.5e308;
  EXPECT_THAT(ValidateInformation(huge, 3).message(),
              HasSubstr("entry of magnitude 1.5e+308, above 1e+100"));
  huge(0, 0) = kMaxInformationEntry;
  EXPECT_TRUE(ValidateInformation(huge, 3).ok());

  Eigen::MatrixXd asymmetric = good;
  asymmetric(0, 1) = 0.5;
  EXPECT_THAT(ValidateInformation(asymmetric, 3).message(), HasSubstr("symmetric"));

  Eigen::MatrixXd indefinite(2, 2);
  indefinite << 1, 2, 2, 1;
  EXPECT_THAT(ValidateInformation(indefinite, 2).message(), HasSubstr("positive definite"));
  EXPECT_FALSE(ValidateInformation(Eigen::MatrixXd::Zero(3, 3), 3).ok());
  Eigen::MatrixXd semidefinite = Eigen::MatrixXd::Identity(3, 3);
  semidefinite(2, 2) = 0.0;
  EXPECT_FALSE(ValidateInformation(semidefinite, 3).ok());
  EXPECT_FALSE(ValidateInformation(-Eigen::MatrixXd::Identity(3, 3), 3).ok());
}

TEST(InformationTest, RepairLeavesPositiveDefiniteUnchanged) {
  std::mt19937 rng(3);
  Eigen::MatrixXd m = testing::RandomInformation(6, &rng);
  const Eigen::MatrixXd before = m;
  EXPECT_FALSE(RepairInformation(&m));
  EXPECT_EQ(m, before);
}

TEST(InformationTest, RepairProjectsToPositiveDefinite) {
  std::mt19937 rng(4);
  for (int trial = 0; trial < 20; ++trial) {
    Eigen::MatrixXd m = RandomIndefinite(&rng);
    const Eigen::MatrixXd before = m;
    ASSERT_FALSE(ValidateInformation(m, 6).ok());
    EXPECT_TRUE(RepairInformation(&m));
    const Status status = ValidateInformation(m, 6);
    EXPECT_TRUE(status.ok()) << status.ToString();
    EXPECT_NEAR((m - m.transpose()).norm(), 0.0, 1e-12 * m.norm());
    // Nearest PD matrix: the positive part of the spectrum is kept.
    const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eigen(before);
    const double largest = eigen.eigenvalues().cwiseAbs().maxCoeff();
    const Eigen::VectorXd clamped =
        eigen.eigenvalues().cwiseMax(kInformationEigenvalueFloor * std::max(largest, 1.0));
    const Eigen::MatrixXd expected =
        eigen.eigenvectors() * clamped.asDiagonal() * eigen.eigenvectors().transpose();
    EXPECT_NEAR((m - expected).norm(), 0.0, 1e-9 * expected.norm());
  }
}

// A repaired matrix should be exactly symmetric: only its upper triangle is written to g2o
// files, while the Cholesky factor used for the residual reads the lower one. RepairInformation
// symmetrizes with `*information = 0.5 * (*information + information->transpose())`, which
// aliases in Eigen (the transpose reads entries already overwritten), so it is not.
TEST(InformationTest, RepairedMatrixIsExactlySymmetric) {
  std::mt19937 rng(4);
  int asymmetric = 0;
  for (int trial = 0; trial < 20; ++trial) {
    Eigen::MatrixXd m = RandomIndefinite(&rng);
    ASSERT_TRUE(RepairInformation(&m));
    if (m != m.transpose()) ++asymmetric;
  }
  EXPECT_EQ(asymmetric, 0) << "of 20 repaired 6x6 matrices";
}

TEST(InformationTest, UpperCholeskyFactorReproducesInformation) {
  std::mt19937 rng(5);
  for (int n : {3, 6}) {
    const Eigen::MatrixXd m = testing::RandomInformation(n, &rng, 50.0);
    const Eigen::MatrixXd u = UpperCholeskyFactor(m);
    ASSERT_EQ(u.rows(), n);
    EXPECT_NEAR((u.transpose() * u - m).norm(), 0.0, 1e-12 * m.norm());
    for (int i = 0; i < n; ++i) {
      for (int j = 0; j < i; ++j) EXPECT_EQ(u(i, j), 0.0);
    }
    const Eigen::VectorXd e = Eigen::VectorXd::Random(n);
    EXPECT_NEAR((u * e).squaredNorm(), e.dot(m * e), 1e-10 * e.dot(m * e));
  }
}

}  // namespace
}  // namespace cairn
