#include "cairn/analysis/tree_connectivity.h"

#include <cmath>
#include <random>

#include <Eigen/Dense>

#include "cairn/analysis/weighted_laplacian.h"
#include "gtest/gtest.h"
#include "structure_test_util.h"

namespace cairn {
namespace {

// Matrix-tree theorem: K_n has n^(n-2) spanning trees, the cycle C_n has n.
TEST(TreeConnectivity, CompleteGraphHasNToTheNMinus2SpanningTrees) {
  for (int n : {3, 4, 5, 8, 12}) {
    TreeConnectivity tc;
    ASSERT_TRUE(
        ComputeTreeConnectivity(testing::MakeStructure(n, testing::CompleteGraph(n)), &tc).ok());
    EXPECT_NEAR(tc.unweighted, (n - 2) * std::log(n), 1e-9) << n;
    EXPECT_NEAR(tc.translation, (n - 2) * std::log(n), 1e-9) << n;
  }
}

TEST(TreeConnectivity, CycleHasNSpanningTrees) {
  for (int n : {3, 5, 10, 100}) {
    TreeConnectivity tc;
    ASSERT_TRUE(
        ComputeTreeConnectivity(testing::MakeStructure(n, testing::CycleGraph(n)), &tc).ok());
    EXPECT_NEAR(tc.unweighted, std::log(n), 1e-9) << n;
  }
}

// Weighted: the sum over spanning trees of the product of their weights. A triangle with
// weights a, b, c has trees {ab, bc, ca}: ab + bc + ca.
TEST(TreeConnectivity, WeightedTriangle) {
  GraphStructure s = testing::MakeStructure(3, testing::CycleGraph(3));
  s.edges[0].rotation = 2.0;
  s.edges[1].rotation = 3.0;
  s.edges[2].rotation = 5.0;
  TreeConnectivity tc;
  ASSERT_TRUE(ComputeTreeConnectivity(s, &tc).ok());
  EXPECT_NEAR(tc.rotation, std::log(2 * 3 + 3 * 5 + 5 * 2), 1e-12);
  EXPECT_NEAR(tc.translation, std::log(3.0), 1e-12);
}

TEST(TreeConnectivity, SparseLogDetMatchesDense) {
  std::mt19937 rng(7);
  const GraphStructure s = testing::RandomStructure(60, 40, &rng);
  ReducedLaplacian reduced;
  ASSERT_TRUE(BuildReducedLaplacian(s, LaplacianPart::kRotation, &reduced).ok());
  double sparse = 0.0;
  ASSERT_TRUE(SparseLogDeterminant(reduced.matrix, &sparse).ok());
  const Eigen::MatrixXd dense(reduced.matrix);
  EXPECT_NEAR(sparse, std::log(dense.determinant()), 1e-9);
}

TEST(TreeConnectivity, SingularMatrixIsAStatus) {
  GraphStructure s = testing::MakeStructure(3, {{0, 1}, {1, 2}});
  Eigen::SparseMatrix<double> l;
  ASSERT_TRUE(
      BuildWeightedLaplacian(s, LaplacianPart::kTranslation, &l).ok());  // not reduced: singular
  double log_det = 0.0;
  EXPECT_EQ(SparseLogDeterminant(l, &log_det).code(), Status::Code::kFailedPrecondition);
}

}  // namespace
}  // namespace cairn
