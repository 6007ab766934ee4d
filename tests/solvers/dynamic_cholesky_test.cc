// DynamicCholesky (solvers/dynamic_cholesky.h): each modification of a factorization solves
// as a fresh factorization of the modified matrix does.
#include "cairn/solvers/dynamic_cholesky.h"

#include <algorithm>
#include <random>
#include <vector>

#include <Eigen/Dense>

#include "gmock/gmock.h"
#include "gtest/gtest.h"

namespace cairn::internal {
namespace {

using ::testing::HasSubstr;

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

SparseColumns UpperColumns(const Eigen::MatrixXd& a) {
  SparseColumns upper;
  for (int j = 0; j < a.cols(); ++j) {
    for (int i = 0; i <= j; ++i) {
      if (a(i, j) != 0.0) upper.Add(i, a(i, j));
    }
    upper.EndColumn();
  }
  upper.Finish();
  return upper;
}

// The upper triangle of after - before: a change of A as RefactorizeRows takes it.
SparseColumns ChangeBetween(const Eigen::MatrixXd& before, const Eigen::MatrixXd& after) {
  return UpperColumns(after - before);
}

// Adds `amount` to A(i, j) and A(j, i) (once on the diagonal).
void AddSymmetric(int i, int j, double amount, Eigen::MatrixXd* a) {
  (*a)(i, j) += amount;
  if (i != j) (*a)(j, i) += amount;
}

Status FactorizeDense(const Eigen::MatrixXd& a, DynamicCholesky* cholesky) {
  return cholesky->Factorize(static_cast<int>(a.rows()), UpperColumns(a));
}

void ExpectSolves(const DynamicCholesky& cholesky, const Eigen::MatrixXd& a) {
  const Eigen::VectorXd b = Eigen::VectorXd::LinSpaced(a.rows(), -1.0, 2.0);
  Eigen::MatrixXd x;
  ASSERT_TRUE(cholesky.Solve(b, &x).ok());
  EXPECT_LT((a * x - b).norm(), 1e-10 * b.norm());
}

// Column k of `a` down to the diagonal, as AddRow takes it.
SparseColumns UpperPartOfColumn(const Eigen::MatrixXd& a, int k) {
  SparseColumns row;
  for (int i = 0; i <= k; ++i) {
    if (a(i, k) != 0.0) row.Add(i, a(i, k));
  }
  row.EndColumn();
  row.Finish();
  return row;
}

// `full`'s leading used x used block, the identity after it (free slots), factorized, then
// rows used.. added one by one from `full`.
void FactorizeLeadingThenAddRows(const Eigen::MatrixXd& full, int used, DynamicCholesky* cholesky) {
  Eigen::MatrixXd a = Eigen::MatrixXd::Identity(full.rows(), full.cols());
  a.topLeftCorner(used, used) = full.topLeftCorner(used, used);
  ASSERT_TRUE(FactorizeDense(a, cholesky).ok());
  for (int k = used; k < full.rows(); ++k) {
    ASSERT_TRUE(cholesky->AddRow(k, UpperPartOfColumn(full, k)).ok());
    a.row(k).head(k + 1) = full.row(k).head(k + 1);
    a.col(k).head(k + 1) = full.col(k).head(k + 1);
    ExpectSolves(*cholesky, a);
  }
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
  // The first 14 scalars in use, the rest free identity slots filled row by row.
  DynamicCholesky cholesky;
  FactorizeLeadingThenAddRows(RandomSpd(20, &rng), 14, &cholesky);
}

// Two chains, 0..19 and 20..39, joined by a dense separator 40..44 eliminated last: the
// elimination tree has two branches under the separator.
Eigen::MatrixXd TwoBranches(std::mt19937* rng) {
  std::uniform_real_distribution<double> value(-1.0, 1.0);
  const int n = 45;
  Eigen::MatrixXd a = Eigen::MatrixXd::Zero(n, n);
  for (int i = 0; i + 1 < 40; ++i) {
    if (i != 19) a(i, i + 1) = a(i + 1, i) = value(*rng);
  }
  for (int s = 40; s < n; ++s) {
    for (int t = 40; t < s; ++t) a(s, t) = a(t, s) = value(*rng);
    a(s, 7) = a(7, s) = value(*rng);
    a(s, 33) = a(33, s) = value(*rng);
  }
  for (int i = 0; i < n; ++i) a(i, i) = a.row(i).cwiseAbs().sum() + 1.0;
  return a;
}

TEST(DynamicCholeskyTest, RowsAffectedAreTheAncestorsOfTheChangedOnes) {
  std::mt19937 rng(11);
  const Eigen::MatrixXd a = TwoBranches(&rng);
  DynamicCholesky cholesky;
  ASSERT_TRUE(FactorizeDense(a, &cholesky).ok());
  // Row 3 of the first chain: its ancestors are 3..19 along the chain's own links, then the
  // separator (19's link to it is fill from the separator's coupling at 7); the second chain is
  // untouched.
  const std::vector<int> rows = cholesky.RowsAffectedBy({3, 3});
  std::vector<int> expected;
  for (int k = 3; k < 20; ++k) expected.push_back(k);
  for (int k = 40; k < 45; ++k) expected.push_back(k);
  EXPECT_EQ(rows, expected);
  EXPECT_EQ(cholesky.RowsAffectedBy({44}), std::vector<int>{44});
}

TEST(DynamicCholeskyTest, RefactorizedRowsSolveAsAFreshFactorization) {
  std::mt19937 rng(13);
  Eigen::MatrixXd a = TwoBranches(&rng);
  DynamicCholesky cholesky;
  ASSERT_TRUE(FactorizeDense(a, &cholesky).ok());
  // First a modification that grows the factor's pattern (a coupling of 2 and 12, and of 25 and
  // the separator), so the rows are recomputed in a pattern CHOLMOD has extended.
  Eigen::MatrixXd c = Eigen::MatrixXd::Zero(a.rows(), 2);
  c(2, 0) = 0.8, c(12, 0) = -0.6, c(25, 1) = 0.5, c(42, 1) = 0.4;
  ASSERT_TRUE(cholesky.Modify(true, Columns(c)).ok());
  a += c * c.transpose();
  // New values among 5, 6, 41 and 42 (as a relinearized factor between them would change them;
  // the pattern kept), larger than A's own: a wrong row keeps a residual.
  const Eigen::MatrixXd before = a;
  AddSymmetric(5, 5, 2.0, &a);
  AddSymmetric(6, 6, 3.0, &a);
  AddSymmetric(5, 6, -1.5, &a);
  AddSymmetric(41, 41, 4.0, &a);
  AddSymmetric(41, 42, 1.0, &a);
  AddSymmetric(42, 42, 0.5, &a);
  const std::vector<int> rows = cholesky.RowsAffectedBy({5, 6, 41, 42});
  EXPECT_LT(rows.size(), 30u);  // the second chain (20..39) is not recomputed
  EXPECT_EQ(std::count_if(rows.begin(), rows.end(), [](int k) { return k >= 20 && k < 40; }), 0);
  ASSERT_TRUE(cholesky.RefactorizeRows(rows, ChangeBetween(before, a)).ok());
  ExpectSolves(cholesky, a);
  // Repeatable: a second change on the re-eliminated factor (back to the first values), and 200
  // more there and back: each rebuilds the rows from the last ones, and the rounding errors they
  // carry do not grow past the solve's tolerance.
  ASSERT_TRUE(cholesky.RefactorizeRows(rows, ChangeBetween(a, before)).ok());
  ExpectSolves(cholesky, before);
  for (int k = 0; k < 100; ++k) {
    ASSERT_TRUE(cholesky.RefactorizeRows(rows, ChangeBetween(before, a)).ok());
    ASSERT_TRUE(cholesky.RefactorizeRows(rows, ChangeBetween(a, before)).ok());
  }
  ExpectSolves(cholesky, before);
  ASSERT_TRUE(cholesky.RefactorizeRows(rows, ChangeBetween(before, a)).ok());
  ExpectSolves(cholesky, a);
}

TEST(DynamicCholeskyTest, EliminationWorkCountsTheColumnsTheRowsRead) {
  std::mt19937 rng(11);
  DynamicCholesky cholesky;
  ASSERT_TRUE(FactorizeDense(TwoBranches(&rng), &cholesky).ok());
  // Below the diagonal: columns 7..18 and 33..38 hold 6 entries (their chain's next row and the
  // separator), 19 and 39 the separator's 5, separator column 40 + t 4 - t, the rest one.
  // A whole factorization: sum of b (b - 1) / 2 = 18 * 15 + 2 * 10 + 6 + 3 + 1 = 300.
  EXPECT_EQ(cholesky.EliminationWork(nullptr), 300.0);
  // Re-eliminating rows reads only their own columns, b^2 + b each: row 44 alone (a root, no
  // entry below its diagonal) 0 although 20 columns reach it; the separator 40..44 (4, 3, 2, 1,
  // 0 entries) 20 + 12 + 6 + 2 = 40; with 19 (5 entries) 70.
  const std::vector<int> root = cholesky.RowsAffectedBy({44});
  ASSERT_EQ(root, std::vector<int>{44});
  EXPECT_EQ(cholesky.EliminationWork(&root), 0.0);
  const std::vector<int> separator = cholesky.RowsAffectedBy({40});
  ASSERT_EQ(separator, (std::vector<int>{40, 41, 42, 43, 44}));
  EXPECT_EQ(cholesky.EliminationWork(&separator), 40.0);
  const std::vector<int> with_19 = cholesky.RowsAffectedBy({19});
  ASSERT_EQ(with_19, (std::vector<int>{19, 40, 41, 42, 43, 44}));
  EXPECT_EQ(cholesky.EliminationWork(&with_19), 70.0);
}

// Rows added by AddRow (CHOLMOD's row addition grows the pattern its own way), then re-eliminated.
TEST(DynamicCholeskyTest, RefactorizedRowsAfterAddedRowsSolveAsAFreshFactorization) {
  std::mt19937 rng(19);
  Eigen::MatrixXd full = TwoBranches(&rng);
  DynamicCholesky cholesky;
  FactorizeLeadingThenAddRows(full, 35, &cholesky);
  if (::testing::Test::HasFatalFailure()) return;
  // New values among 12, 13 and among 37, 38 (37 one of the added rows).
  const Eigen::MatrixXd before = full;
  AddSymmetric(12, 12, 1.0, &full);
  AddSymmetric(12, 13, 0.4, &full);
  AddSymmetric(13, 13, 2.0, &full);
  AddSymmetric(37, 37, 3.0, &full);
  AddSymmetric(37, 38, -0.8, &full);
  const std::vector<int> rows = cholesky.RowsAffectedBy({12, 13, 37, 38});
  ASSERT_TRUE(cholesky.RefactorizeRows(rows, ChangeBetween(before, full)).ok());
  ExpectSolves(cholesky, full);
}

TEST(DynamicCholeskyTest, RefactorizedRowsRefuseWhatTheFactorCannotHold) {
  std::mt19937 rng(17);
  const Eigen::MatrixXd a = TwoBranches(&rng);
  DynamicCholesky cholesky;
  // A value change that leaves A indefinite.
  Eigen::MatrixXd indefinite = a;
  indefinite(10, 10) = -1.0;
  ASSERT_TRUE(FactorizeDense(a, &cholesky).ok());
  Status status =
      cholesky.RefactorizeRows(cholesky.RowsAffectedBy({10}), ChangeBetween(a, indefinite));
  EXPECT_EQ(status.code(), Status::Code::kFailedPrecondition) << status.ToString();
  EXPECT_THAT(status.message(), HasSubstr("not positive definite"));
  EXPECT_FALSE(cholesky.factorized());
  EXPECT_EQ(cholesky.RefactorizeRows({0}, ChangeBetween(a, a)).code(),
            Status::Code::kFailedPrecondition);  // nothing factorized
  // Refused before anything is written: rows out of order or missing an ancestor, a change of
  // another size, one outside the listed rows (9 is below 10, not above it) or below the
  // diagonal, an entry outside the factor's pattern (row 0 coupled to row 30 of the other
  // branch).
  ASSERT_TRUE(FactorizeDense(a, &cholesky).ok());
  const std::vector<int> rows = cholesky.RowsAffectedBy({10});
  const std::vector<int> reversed(rows.rbegin(), rows.rend());
  Eigen::MatrixXd changed = a;
  AddSymmetric(10, 10, 1.0, &changed);
  status = cholesky.RefactorizeRows(reversed, ChangeBetween(a, changed));
  EXPECT_EQ(status.code(), Status::Code::kInvalidArgument);
  EXPECT_THAT(status.message(), HasSubstr("not ascending"));
  status = cholesky.RefactorizeRows({10}, ChangeBetween(a, changed));
  EXPECT_EQ(status.code(), Status::Code::kInvalidArgument);
  EXPECT_THAT(status.message(), HasSubstr("miss an ancestor"));
  status = cholesky.RefactorizeRows(rows, UpperColumns(Eigen::MatrixXd::Identity(40, 40)));
  EXPECT_EQ(status.code(), Status::Code::kInvalidArgument);
  EXPECT_THAT(status.message(), HasSubstr("columns do not match"));
  Eigen::MatrixXd below = a;
  AddSymmetric(9, 10, 0.1, &below);
  status = cholesky.RefactorizeRows(rows, ChangeBetween(a, below));
  EXPECT_EQ(status.code(), Status::Code::kInvalidArgument);
  EXPECT_THAT(status.message(), HasSubstr("outside the listed rows"));
  SparseColumns lower = ChangeBetween(a, changed);
  lower.rows[0] = 11;  // column 10's one entry moved below its diagonal
  status = cholesky.RefactorizeRows(rows, lower);
  EXPECT_EQ(status.code(), Status::Code::kInvalidArgument);
  EXPECT_THAT(status.message(), HasSubstr("below the diagonal"));
  lower.rows[0] = -1;
  status = cholesky.RefactorizeRows(rows, lower);
  EXPECT_EQ(status.code(), Status::Code::kInvalidArgument);
  EXPECT_THAT(status.message(), HasSubstr("out of range"));
  Eigen::MatrixXd coupled = a;
  AddSymmetric(0, 30, 0.1, &coupled);
  status = cholesky.RefactorizeRows(cholesky.RowsAffectedBy({0, 30}), ChangeBetween(a, coupled));
  EXPECT_EQ(status.code(), Status::Code::kInvalidArgument) << status.ToString();
  EXPECT_THAT(status.message(), HasSubstr("outside the factor's pattern"));
  ASSERT_TRUE(cholesky.factorized());
  ExpectSolves(cholesky, a);
}

TEST(DynamicCholeskyTest, InverseBlocksAreTheDenseInverses) {
  std::mt19937 rng(7);
  const Eigen::MatrixXd a = RandomSpd(40, &rng);
  DynamicCholesky cholesky;
  ASSERT_TRUE(FactorizeDense(a, &cholesky).ok());
  const Eigen::MatrixXd inverse = a.inverse();
  // Any order, scattered over the tree; after modifications the same holds.
  for (const std::vector<int>& scalars :
       std::vector<std::vector<int>>{{0}, {39}, {17, 3, 30}, {5, 6, 7, 21, 22, 23}}) {
    Eigen::MatrixXd block;
    ASSERT_TRUE(cholesky.InverseBlock(scalars, &block).ok());
    ASSERT_EQ(block.rows(), static_cast<Eigen::Index>(scalars.size()));
    for (size_t r = 0; r < scalars.size(); ++r) {
      for (size_t c = 0; c < scalars.size(); ++c)
        EXPECT_NEAR(block(r, c), inverse(scalars[r], scalars[c]), 1e-12) << r << ", " << c;
    }
  }
  Eigen::MatrixXd c = Eigen::MatrixXd::Zero(40, 1);
  c(4, 0) = 0.7;
  c(33, 0) = -1.1;
  ASSERT_TRUE(cholesky.Modify(true, Columns(c)).ok());
  const Eigen::MatrixXd modified = (a + c * c.transpose()).inverse();
  Eigen::MatrixXd block;
  ASSERT_TRUE(cholesky.InverseBlock({33, 4}, &block).ok());
  EXPECT_NEAR(block(0, 0), modified(33, 33), 1e-12);
  EXPECT_NEAR(block(0, 1), modified(33, 4), 1e-12);
  EXPECT_NEAR(block(1, 1), modified(4, 4), 1e-12);
  EXPECT_THAT(cholesky.InverseBlock({3, 3}, &block).message(), HasSubstr("repeated"));
  EXPECT_THAT(cholesky.InverseBlock({40}, &block).message(), HasSubstr("out of range"));
  DynamicCholesky empty;
  EXPECT_EQ(empty.InverseBlock({0}, &block).code(), Status::Code::kFailedPrecondition);
}

// An arrow matrix: two independent chains (0-9, 10-19) coupled only through the last scalar
// (20), so the elimination tree branches and a scalar's ancestors are its own chain and the root.
TEST(DynamicCholeskyTest, InverseBlocksFollowABranchedTree) {
  Eigen::MatrixXd a = Eigen::MatrixXd::Zero(21, 21);
  for (int i = 0; i < 21; ++i) a(i, i) = 4.0;
  for (int i : {0, 10}) {
    for (int k = i; k < i + 9; ++k) a(k, k + 1) = a(k + 1, k) = -1.0;
    a(i + 9, 20) = a(20, i + 9) = 0.5;
  }
  DynamicCholesky cholesky;
  ASSERT_TRUE(FactorizeDense(a, &cholesky).ok());
  EXPECT_EQ(cholesky.RowsAffectedBy({3}).size(), 8u);  // 3..9 and the root
  const Eigen::MatrixXd inverse = a.inverse();
  const std::vector<int> scalars = {3, 15, 20, 0};
  Eigen::MatrixXd block;
  ASSERT_TRUE(cholesky.InverseBlock(scalars, &block).ok());
  for (size_t r = 0; r < scalars.size(); ++r) {
    for (size_t c = 0; c < scalars.size(); ++c)
      EXPECT_NEAR(block(r, c), inverse(scalars[r], scalars[c]), 1e-12) << r << ", " << c;
  }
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
