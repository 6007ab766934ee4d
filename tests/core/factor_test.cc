// Factor kinds by their vertices: odometry between consecutive ids, loop closures otherwise.
#include "cairn/core/factor.h"

#include <limits>

#include "gtest/gtest.h"

namespace cairn {
namespace {

Factor Edge(VertexId a, VertexId b) {
  Factor factor;
  factor.vertices = {a, b};
  return factor;
}

TEST(FactorTest, ConsecutiveIdsAreOdometryEverythingElseALoopClosure) {
  EXPECT_EQ(ClassifyEdge(Edge(5, 6)), EdgeKind::kOdometry);
  EXPECT_EQ(ClassifyEdge(Edge(6, 5)), EdgeKind::kOdometry);
  EXPECT_EQ(ClassifyEdge(Edge(-1, 0)), EdgeKind::kOdometry);
  EXPECT_EQ(ClassifyEdge(Edge(5, 7)), EdgeKind::kLoopClosure);
  EXPECT_EQ(ClassifyEdge(Edge(9, 0)), EdgeKind::kLoopClosure);
  // Far apart ids of opposite sign: no overflow turns them into neighbours.
  EXPECT_EQ(
      ClassifyEdge(Edge(std::numeric_limits<int64_t>::min(), std::numeric_limits<int64_t>::max())),
      EdgeKind::kLoopClosure);
  EXPECT_TRUE(IsBinaryFactor(Edge(1, 2)));
  Factor prior;
  prior.vertices = {1};
  EXPECT_FALSE(IsBinaryFactor(prior));
}

}  // namespace
}  // namespace cairn
