#include "cairn/solvers/chordal_initialization.h"

#include <random>

#include "cairn/core/pose.h"
#include "cairn/core/spanning_tree.h"
#include "cairn/solvers/optimizer.h"
#include "cairn/toolkit/simulation.h"
#include "gtest/gtest.h"
#include "simulation_test_util.h"

namespace cairn {
namespace {

using testing::BuiltinRegistry;

// Noise this small makes the measurements exact to ~1e-12.
SimulationOptions NoiseFree() {
  SimulationOptions options;
  options.pose_count = 48;
  options.poses_per_ring = 12;
  options.translation_sigma = 1e-12;
  options.rotation_sigma = 1e-12;
  return options;
}

// Overwrites every estimate but vertex 0's (the gauge) with a random pose.
void Scramble(PoseGraph* graph) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> uniform(-3.0, 3.0);
  for (const Vertex& vertex : graph->vertices()) {
    if (vertex.id == 0) continue;
    double estimate[7];
    if (IsPoseOfKind(vertex, VertexKind::kSE2)) {
      SE2(uniform(rng), uniform(rng), uniform(rng)).ToArray(estimate);
    } else {
      SE3(Eigen::Vector3d(uniform(rng), uniform(rng), uniform(rng)),
          Eigen::Quaterniond(uniform(rng), uniform(rng), uniform(rng), uniform(rng)).normalized())
          .ToArray(estimate);
    }
    ASSERT_TRUE(graph->SetEstimate(vertex.id, estimate).ok());
  }
}

TEST(ChordalInitializationTest, RecoversExactSE3PosesFromNoiseFreeMeasurements) {
  SimulatedGraph truth;
  PoseGraph graph = testing::Simulated(NoiseFree(), &truth);
  Scramble(&graph);
  double scrambled_chi2 = 0.0;
  ASSERT_TRUE(ComputeChi2(graph, &scrambled_chi2).ok());
  ASSERT_GT(scrambled_chi2, 1e6);

  ASSERT_TRUE(InitializeChordal(&graph).ok());
  for (size_t k = 0; k < truth.ids.size(); ++k) {
    const SE3 expected = SE3::FromArray(truth.ground_truth[k].data());
    const SE3 actual = SE3::FromArray(graph.FindVertex(truth.ids[k])->estimate.data());
    EXPECT_LT((actual.t - expected.t).norm(), 1e-6) << "vertex " << truth.ids[k];
    EXPECT_LT(actual.q.angularDistance(expected.q), 1e-6) << "vertex " << truth.ids[k];
  }
}

TEST(ChordalInitializationTest, RecoversExactSE2PosesFromNoiseFreeMeasurements) {
  SimulatedGraph truth;
  PoseGraph graph = testing::Simulated(testing::InWorld(World::kManhattan, NoiseFree()), &truth);
  Scramble(&graph);
  ASSERT_TRUE(InitializeChordal(&graph).ok());
  for (size_t k = 0; k < truth.ids.size(); ++k) {
    const SE2 expected = SE2::FromArray(truth.ground_truth[k].data());
    const SE2 actual = SE2::FromArray(graph.FindVertex(truth.ids[k])->estimate.data());
    EXPECT_LT((actual.t - expected.t).norm(), 1e-6) << "vertex " << truth.ids[k];
    EXPECT_LT(std::abs(WrapAngle(actual.theta - expected.theta)), 1e-6)
        << "vertex " << truth.ids[k];
  }
}

TEST(ChordalInitializationTest, KeepsTheFixedVertexAsGauge) {
  SimulatedGraph truth;
  PoseGraph graph = testing::Simulated(testing::InWorld(World::kManhattan, NoiseFree()), &truth);
  const double moved[3] = {5.0, -2.0, 0.5};
  ASSERT_TRUE(graph.SetEstimate(7, moved).ok());
  ASSERT_TRUE(graph.SetFixed(7, true).ok());
  ASSERT_TRUE(InitializeChordal(&graph).ok());
  const Vertex& fixed = *graph.FindVertex(7);
  EXPECT_EQ(fixed.estimate[0], 5.0);
  EXPECT_EQ(fixed.estimate[1], -2.0);
  EXPECT_EQ(fixed.estimate[2], 0.5);
  // The rest moved rigidly with it: poses relative to vertex 7 are the true ones.
  const SE2 true_fixed = SE2::FromArray(truth.ground_truth[7].data());
  for (size_t k = 0; k < truth.ids.size(); ++k) {
    const SE2 expected = true_fixed.Between(SE2::FromArray(truth.ground_truth[k].data()));
    const SE2 actual =
        SE2::FromArray(fixed.estimate.data())
            .Between(SE2::FromArray(graph.FindVertex(truth.ids[k])->estimate.data()));
    EXPECT_LT((actual.t - expected.t).norm(), 1e-6) << "vertex " << truth.ids[k];
    EXPECT_LT(std::abs(WrapAngle(actual.theta - expected.theta)), 1e-6)
        << "vertex " << truth.ids[k];
  }
}

TEST(ChordalInitializationTest, FailsWithoutRelativePoseFactors) {
  PoseGraph graph(&BuiltinRegistry());
  const double origin[3] = {0.0, 0.0, 0.0};
  ASSERT_TRUE(graph.AddVertex(0, VertexKind::kSE2, origin).ok());
  EXPECT_FALSE(InitializeChordal(&graph).ok());
}

}  // namespace
}  // namespace cairn

namespace cairn {
namespace {

// Every FIX'd vertex is a constant of the optimizer, so no initializer may move one.
TEST(InitializationTest, EveryFixedVertexKeepsItsPose) {
  for (const bool chordal : {false, true}) {
    SimulatedGraph truth;
    PoseGraph graph = testing::Simulated(testing::InWorld(World::kManhattan, NoiseFree()), &truth);
    const double first[3] = {1.0, 2.0, 0.3};
    const double second[3] = {-4.0, 0.5, -1.2};
    ASSERT_TRUE(graph.SetEstimate(3, first).ok());
    ASSERT_TRUE(graph.SetEstimate(20, second).ok());
    ASSERT_TRUE(graph.SetFixed(3, true).ok());
    ASSERT_TRUE(graph.SetFixed(20, true).ok());
    ASSERT_TRUE((chordal ? InitializeChordal(&graph) : InitializeFromSpanningTree(&graph)).ok());
    for (int k = 0; k < 3; ++k) {
      EXPECT_EQ(graph.FindVertex(3)->estimate[k], first[k]) << (chordal ? "chordal" : "tree");
      EXPECT_EQ(graph.FindVertex(20)->estimate[k], second[k]) << (chordal ? "chordal" : "tree");
    }
  }
}

}  // namespace
}  // namespace cairn
