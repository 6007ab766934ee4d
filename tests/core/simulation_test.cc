// Simulated graphs: sizes, ids, ground truth, noise level of the measurements, determinism
// by seed, option validation.
#include "cairn/core/simulation.h"

#include <cmath>

#include "cairn/core/pose.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "test_util.h"

namespace cairn {
namespace {

using testing::BuiltinRegistry;

// Sum of squared whitened errors of the measurements against the ground truth: chi2 of the
// true poses, which should be about (number of factors) * error_size.
double Chi2AtGroundTruth(const PoseGraph& graph, const SimulatedGraph& truth) {
  PoseGraph at_truth = graph;
  for (size_t i = 0; i < truth.ids.size(); ++i) {
    EXPECT_TRUE(at_truth.SetEstimate(truth.ids[i], truth.ground_truth[i].data()).ok());
  }
  return testing::IndependentChi2(at_truth);
}

TEST(SimulationTest, SphereStructureAndNoise) {
  SimulationOptions options;
  options.rings = 5;
  options.poses_per_ring = 16;
  PoseGraph graph(&BuiltinRegistry());
  SimulatedGraph truth;
  ASSERT_TRUE(SimulateSphere(options, &graph, &truth).ok());
  const int n = options.rings * options.poses_per_ring;
  ASSERT_EQ(graph.vertices().size(), static_cast<size_t>(n));
  ASSERT_EQ(truth.ids.size(), static_cast<size_t>(n));
  ASSERT_EQ(truth.ground_truth.size(), static_cast<size_t>(n));
  // Odometry n-1, loop closures one ring down for every pose after the first ring.
  EXPECT_EQ(graph.factors().size(), static_cast<size_t>((n - 1) + (n - options.poses_per_ring)));
  for (const Factor& factor : graph.factors()) EXPECT_EQ(factor.tag, "EDGE_SE3:QUAT");
  for (size_t i = 0; i < truth.ids.size(); ++i) {
    const Vertex* vertex = graph.FindVertex(truth.ids[i]);
    ASSERT_NE(vertex, nullptr);
    EXPECT_EQ(vertex->kind, VertexKind::kSE3);
    const Eigen::Vector3d p(truth.ground_truth[i][0], truth.ground_truth[i][1], truth.ground_truth[i][2]);
    EXPECT_NEAR(p.norm(), options.radius, 1e-9);  // on the sphere
    EXPECT_NEAR(Eigen::Map<const Eigen::Vector4d>(truth.ground_truth[i].data() + 3).norm(), 1.0, 1e-12);
  }
  // The first estimate is the true first pose.
  for (int k = 0; k < 7; ++k) EXPECT_EQ(graph.vertices()[0].estimate[k], truth.ground_truth[0][k]);
  // Measurement noise matches the information: chi2 at the truth ~ 6 per factor.
  const double expected = 6.0 * graph.factors().size();
  EXPECT_NEAR(Chi2AtGroundTruth(graph, truth), expected, 5.0 * std::sqrt(2.0 * expected));
}

TEST(SimulationTest, ManhattanStructureAndNoise) {
  SimulationOptions options;
  options.rings = 4;
  options.poses_per_ring = 25;
  options.radius = 3.0;
  PoseGraph graph(&BuiltinRegistry());
  SimulatedGraph truth;
  ASSERT_TRUE(SimulateManhattan(options, &graph, &truth).ok());
  ASSERT_EQ(graph.vertices().size(), 100u);
  EXPECT_GT(graph.factors().size(), 99u);  // odometry plus loop closures
  for (size_t i = 0; i < truth.ids.size(); ++i) {
    // Grid positions, headings multiples of 90 degrees.
    EXPECT_NEAR(std::remainder(truth.ground_truth[i][0], options.radius), 0.0, 1e-9);
    EXPECT_NEAR(std::remainder(truth.ground_truth[i][1], options.radius), 0.0, 1e-9);
    EXPECT_NEAR(std::remainder(truth.ground_truth[i][2], M_PI / 2), 0.0, 1e-12);
  }
  int odometry = 0;
  for (const Factor& factor : graph.factors()) {
    EXPECT_EQ(factor.tag, "EDGE_SE2");
    if (factor.vertices[1] == factor.vertices[0] + 1) ++odometry;
    else EXPECT_GT(factor.vertices[1] - factor.vertices[0], 2);  // closures reach back >= 3 poses
  }
  EXPECT_GE(odometry, 99);
  const double expected = 3.0 * graph.factors().size();
  EXPECT_NEAR(Chi2AtGroundTruth(graph, truth), expected, 5.0 * std::sqrt(2.0 * expected));
}

TEST(SimulationTest, SameSeedSameGraphOtherSeedOtherGraph) {
  SimulationOptions options;
  options.rings = 3;
  options.poses_per_ring = 10;
  PoseGraph a(&BuiltinRegistry()), b(&BuiltinRegistry()), c(&BuiltinRegistry());
  ASSERT_TRUE(SimulateSphere(options, &a, nullptr).ok());
  ASSERT_TRUE(SimulateSphere(options, &b, nullptr).ok());
  options.seed = 2;
  ASSERT_TRUE(SimulateSphere(options, &c, nullptr).ok());
  ASSERT_EQ(a.factors().size(), b.factors().size());
  for (size_t i = 0; i < a.factors().size(); ++i) {
    EXPECT_EQ(a.factors()[i].measurement, b.factors()[i].measurement);
  }
  EXPECT_NE(a.factors()[1].measurement, c.factors()[1].measurement);
}

TEST(SimulationTest, RejectsBadOptionsAndNonEmptyGraphs) {
  const auto expect_rejected = [](SimulationOptions options) {
    EXPECT_FALSE(options.Validate().ok());
    PoseGraph graph(&BuiltinRegistry());
    EXPECT_FALSE(SimulateSphere(options, &graph, nullptr).ok());
    EXPECT_FALSE(SimulateManhattan(options, &graph, nullptr).ok());
    EXPECT_TRUE(graph.vertices().empty());
  };
  SimulationOptions o;
  o.rings = 0;
  expect_rejected(o);
  o = SimulationOptions();
  o.poses_per_ring = 1;
  expect_rejected(o);
  o = SimulationOptions();
  o.radius = -1;
  expect_rejected(o);
  o = SimulationOptions();
  o.translation_sigma = 0;
  expect_rejected(o);
  o = SimulationOptions();
  o.rotation_sigma = std::nan("");
  expect_rejected(o);

  PoseGraph graph(&BuiltinRegistry());
  const double x[3] = {0, 0, 0};
  ASSERT_TRUE(graph.AddVertex(0, VertexKind::kSE2, x).ok());
  EXPECT_FALSE(SimulateManhattan(SimulationOptions(), &graph, nullptr).ok());
  EXPECT_FALSE(SimulateSphere(SimulationOptions(), &graph, nullptr).ok());
  EXPECT_EQ(graph.vertices().size(), 1u);
}

}  // namespace
}  // namespace cairn
