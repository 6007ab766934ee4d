// The built-in variable types (pose_variables.h, point_variables.h) as registered with the
// factors: their sizes, manifolds, identities and relative-pose factors, and the SE3 pose's
// quaternion normalization (the same bits at every alignment, no overflow).
#include "cairn/factors/pose_variables.h"

#include <algorithm>
#include <cmath>
#include <random>

#include "builtin_test_util.h"
#include "cairn/core/factor_registry.h"
#include "cairn/core/pose_graph.h"
#include "cairn/core/variable_type.h"
#include "cairn/factors/builtin_factors.h"
#include "cairn/factors/point_variables.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"

namespace cairn {
namespace {

using ::testing::ElementsAre;

TEST(VariableTypeTest, BuiltinsAreRegisteredWithTheFactors) {
  FactorRegistry registry;
  EXPECT_TRUE(registry.VariableTags().empty());
  ASSERT_TRUE(RegisterBuiltinFactors(&registry).ok());
  EXPECT_THAT(registry.VariableTags(),
              ElementsAre("VERTEX_SE2", "VERTEX_SE3:QUAT", "VERTEX_TRACKXYZ", "VERTEX_XY"));
  const VariableType* se2 = registry.FindVariable(kVertexSE2Tag);
  ASSERT_NE(se2, nullptr);
  EXPECT_EQ(se2->name, "SE2");
  EXPECT_EQ(se2->ambient_size, 3);
  EXPECT_EQ(se2->tangent_size, 3);
  EXPECT_TRUE(se2->holds_gauge);
  ASSERT_NE(se2->manifold, nullptr);
  EXPECT_EQ(se2->manifold->TangentSize(), 3);
  const VariableType* se3 = registry.FindVariable(kVertexSE3Tag);
  ASSERT_NE(se3, nullptr);
  EXPECT_EQ(se3->ambient_size, 7);
  EXPECT_EQ(se3->tangent_size, 6);
  EXPECT_THAT(se3->identity, ElementsAre(0, 0, 0, 0, 0, 0, 1));
  const VariableType* xy = registry.FindVariable(kPointXYTag);
  ASSERT_NE(xy, nullptr);
  EXPECT_EQ(xy->ambient_size, 2);
  EXPECT_EQ(xy->manifold, nullptr);  // Euclidean
  EXPECT_FALSE(xy->holds_gauge);
  EXPECT_EQ(registry.FindVariable(kPointXYZTag)->ambient_size, 3);
  EXPECT_EQ(registry.FindVariable("EDGE_SE2"), nullptr);  // a factor tag
  EXPECT_EQ(registry.Find(kVertexSE2Tag), nullptr);
  // The relative-pose factor of each pose type, as the TORO reader finds it.
  ASSERT_NE(registry.FindRelativePoseFactor(kVertexSE2Tag), nullptr);
  EXPECT_EQ(registry.FindRelativePoseFactor(kVertexSE2Tag)->tag, "EDGE_SE2");
  EXPECT_EQ(registry.FindRelativePoseFactor(kVertexSE3Tag)->tag, "EDGE_SE3:QUAT");
  EXPECT_EQ(registry.FindRelativePoseFactor(kPointXYTag), nullptr);
}

// Eigen's stableNorm splits its sum where the data becomes 16-byte aligned; the quaternion's
// normalization must not depend on where the estimate lives.
TEST(VariableTypeTest, QuaternionNormalizationIsTheSameAtEveryAlignment) {
  const VariableType se3 = PoseSE3VariableType();
  std::mt19937 rng(3);
  for (int trial = 0; trial < 200; ++trial) {
    double reference[7];
    for (double& value : reference) value = testing::Uniform(&rng, -1.0, 1.0);
    alignas(16) double buffer[9];
    double results[2][7];
    for (int shift = 0; shift < 2; ++shift) {
      std::copy(reference, reference + 7, buffer + shift);
      ASSERT_TRUE(NormalizeEstimate(se3, buffer + shift).ok());
      std::copy(buffer + shift, buffer + shift + 7, results[shift]);
    }
    for (int i = 0; i < 7; ++i) EXPECT_EQ(results[0][i], results[1][i]) << trial << " " << i;
  }
}

// A sum of squares of 1e200 overflows to inf; the quaternion must still come out unit.
TEST(PoseGraphQuaternionTest, HugeQuaternionComponentsNormalizeWithoutOverflow) {
  PoseGraph graph(&testing::BuiltinRegistry());
  const double huge[7] = {0, 0, 0, 1e200, 0, 0, 1e200};
  ASSERT_TRUE(graph.AddVertex(0, VertexKind::kSE3, huge).ok());
  const Vertex& vertex = *graph.FindVertex(0);
  EXPECT_NEAR(vertex.estimate[3], std::sqrt(0.5), 1e-15);
  EXPECT_NEAR(vertex.estimate[6], std::sqrt(0.5), 1e-15);
}

}  // namespace
}  // namespace cairn
