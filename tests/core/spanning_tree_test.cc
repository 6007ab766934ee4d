// InitializeFromSpanningTree: estimates composed along a BFS tree from each component's gauge
// vertex (FIX'd, else lowest id), which keeps its estimate; over the core's test types
// (core_test_util.h). On a simulated graph of the built-ins: tests/solvers/initial_guess_test.cc.
#include "cairn/core/spanning_tree.h"

#include "core_test_util.h"
#include "gtest/gtest.h"
#include "test_util.h"

namespace cairn {
namespace {

using testing::CoreTestRegistry;

TEST(SpanningTreeTest, RootsAtTheFixedVertexPerComponent) {
  PoseGraph graph(&CoreTestRegistry());
  ASSERT_TRUE(
      testing::ReadsInto("VERTEX_SE2 0 0 0 0\n"
                         "VERTEX_SE2 1 0 0 0\n"
                         "VERTEX_SE2 2 5 5 1\n"
                         "VERTEX_SE2 10 3 3 0\n"
                         "VERTEX_SE2 11 9 9 9\n"
                         "VERTEX_SE2 20 4 4 4\n"
                         "FIX 2\n"
                         "EDGE_TEST_SE2 0 1 1 0 0 1 0 0 1 0 1\n"
                         "EDGE_TEST_SE2 1 2 1 0 0.5 1 0 0 1 0 1\n"
                         "EDGE_TEST_SE2 10 11 0 1 0 1 0 0 1 0 1\n",
                         &graph));
  ASSERT_TRUE(InitializeFromSpanningTree(&graph).ok());
  // Component {0, 1, 2} is rooted at the FIX'd 2, which keeps (5, 5, 1).
  EXPECT_EQ(graph.FindVertex(2)->estimate[0], 5.0);
  EXPECT_EQ(graph.FindVertex(2)->estimate[2], 1.0);
  const double z12[3] = {1, 0, 0.5}, z01[3] = {1, 0, 0};
  const Eigen::Isometry2d x1 =
      testing::Isometry2(graph.FindVertex(2)->estimate.data()) * testing::Isometry2(z12).inverse();
  const Eigen::Isometry2d x0 = x1 * testing::Isometry2(z01).inverse();
  EXPECT_NEAR(
      (testing::Isometry2(graph.FindVertex(1)->estimate.data()).matrix() - x1.matrix()).norm(), 0,
      1e-12);
  EXPECT_NEAR(
      (testing::Isometry2(graph.FindVertex(0)->estimate.data()).matrix() - x0.matrix()).norm(), 0,
      1e-12);
  // Component {10, 11} is rooted at its lowest id.
  EXPECT_EQ(graph.FindVertex(10)->estimate[0], 3.0);
  EXPECT_NEAR(graph.FindVertex(11)->estimate[0], 3.0, 1e-12);
  EXPECT_NEAR(graph.FindVertex(11)->estimate[1], 4.0, 1e-12);
  // The isolated vertex keeps its estimate.
  EXPECT_EQ(graph.FindVertex(20)->estimate[2], 4.0);
}

}  // namespace
}  // namespace cairn
