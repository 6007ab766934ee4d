#include "cairn/analysis/weighted_laplacian.h"

#include <Eigen/Dense>

#include "gtest/gtest.h"
#include "structure_test_util.h"

namespace cairn {
namespace {

// A triangle 0-1-2 plus the pendant 2-3, weights by hand.
TEST(WeightedLaplacian, SmallGraphByHand) {
  GraphStructure s = testing::MakeStructure(4, {{0, 1}, {1, 2}, {2, 0}, {2, 3}});
  s.edges[0].translation = 1.0;
  s.edges[1].translation = 2.0;
  s.edges[2].translation = 3.0;
  s.edges[3].translation = 4.0;
  Eigen::SparseMatrix<double> l;
  ASSERT_TRUE(BuildWeightedLaplacian(s, LaplacianPart::kTranslation, &l).ok());
  Eigen::Matrix4d expected;
  expected << 4, -1, -3, 0,  //
      -1, 3, -2, 0,          //
      -3, -2, 9, -4,         //
      0, 0, -4, 4;
  EXPECT_TRUE(Eigen::MatrixXd(l).isApprox(expected)) << Eigen::MatrixXd(l);

  // Reduced: vertex 0 removed, a ground weight of 0.5 on vertex 3.
  s.ground_translation[3] = 0.5;
  ReducedLaplacian reduced;
  ASSERT_TRUE(BuildReducedLaplacian(s, LaplacianPart::kTranslation, &reduced).ok());
  Eigen::Matrix3d expected_reduced;
  expected_reduced << 3, -2, 0, -2, 9, -4, 0, -4, 4.5;
  EXPECT_TRUE(Eigen::MatrixXd(reduced.matrix).isApprox(expected_reduced))
      << Eigen::MatrixXd(reduced.matrix);
  EXPECT_EQ(reduced.row_of, (std::vector<int>{-1, 0, 1, 2}));

  std::vector<double> degrees;
  ASSERT_TRUE(WeightedDegrees(s, LaplacianPart::kTranslation, &degrees).ok());
  EXPECT_EQ(degrees, (std::vector<double>{4, 3, 9, 4.5}));
  // T-optimality: d_t * (3 + 9 + 4.5) + d_r * (unit rotation degrees of 1, 2, 3: 2 + 3 + 1).
  double t_opt = 0.0;
  ASSERT_TRUE(ComputeTOptimality(s, &t_opt).ok());
  EXPECT_DOUBLE_EQ(t_opt, 2 * 16.5 + 1 * 6.0);
}

TEST(WeightedLaplacian, RotationPartUsesRotationWeights) {
  GraphStructure s = testing::MakeStructure(2, {{0, 1}}, 2.0, 7.0);
  Eigen::SparseMatrix<double> l;
  ASSERT_TRUE(BuildWeightedLaplacian(s, LaplacianPart::kRotation, &l).ok());
  EXPECT_DOUBLE_EQ(l.coeff(0, 1), -7.0);
  EXPECT_DOUBLE_EQ(l.coeff(1, 1), 7.0);
}

}  // namespace
}  // namespace cairn
