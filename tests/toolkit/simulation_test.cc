// Simulated worlds: sizes, ids, ground truth consistency, noise level of the measurements, loop
// selection and outliers, determinism by seed, option validation.
#include "cairn/toolkit/simulation.h"

#include <cmath>
#include <functional>
#include <set>
#include <string>
#include <vector>

#include "cairn/core/pose.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "simulation_test_util.h"

namespace cairn {
namespace {

using testing::BuiltinRegistry;
using testing::InWorld;

constexpr World kAllWorlds[] = {World::kSphere, World::kGrid3d, World::kManhattan, World::kCorridor,
                                World::kGarage};

// Sum of squared whitened errors of the measurements against the ground truth: chi2 of the
// true poses, which should be about (number of factors) * error_size.
double Chi2AtGroundTruth(const PoseGraph& graph, const SimulatedGraph& truth) {
  PoseGraph at_truth = graph;
  for (size_t i = 0; i < truth.ids.size(); ++i) {
    EXPECT_TRUE(at_truth.SetEstimate(truth.ids[i], truth.ground_truth[i].data()).ok());
  }
  return testing::IndependentChi2(at_truth);
}

SimulationOptions Options(World world, int64_t poses) {
  SimulationOptions options;
  options.world = world;
  options.pose_count = poses;
  return options;
}

// Largest difference between a measurement and the true relative pose it measures: the
// translation's distance (metres) and the rotation's angle (radians).
double LargestMeasurementError(const PoseGraph& graph, const SimulatedGraph& truth, size_t end) {
  double largest = 0.0;
  for (size_t i = 0; i < end; ++i) {
    const Factor& factor = graph.factors()[i];
    const double* a = truth.ground_truth[factor.vertices[0]].data();
    const double* b = truth.ground_truth[factor.vertices[1]].data();
    if (truth.kind == VertexKind::kSE2) {
      const SE2 expected = SE2::FromArray(a).Between(SE2::FromArray(b));
      const SE2 z = SE2::FromArray(factor.measurement.data());
      largest = std::max(
          {largest, (z.t - expected.t).norm(), std::abs(WrapAngle(z.theta - expected.theta))});
    } else {
      const SE3 expected = SE3::FromArray(a).Between(SE3::FromArray(b));
      const SE3 z = SE3::FromArray(factor.measurement.data());
      largest = std::max({largest, (z.t - expected.t).norm(), z.q.angularDistance(expected.q)});
    }
  }
  return largest;
}

TEST(SimulationTest, EveryWorldHasTheRequestedPosesAndConsistentGroundTruth) {
  for (World world : kAllWorlds) {
    SCOPED_TRACE(WorldName(world));
    SimulationOptions options = Options(world, 400);
    options.translation_sigma = 1e-9;
    options.rotation_sigma = 1e-9;
    PoseGraph graph(&BuiltinRegistry());
    SimulatedGraph truth;
    const Status status = Simulate(options, &graph, &truth);
    ASSERT_TRUE(status.ok()) << status.ToString();
    const VertexKind kind = IsPlanarWorld(world) ? VertexKind::kSE2 : VertexKind::kSE3;
    EXPECT_EQ(truth.kind, kind);
    ASSERT_EQ(graph.vertices().size(), 400u);
    ASSERT_EQ(truth.ids.size(), 400u);
    ASSERT_EQ(truth.ground_truth.size(), 400u);
    for (size_t i = 0; i < truth.ids.size(); ++i) {
      EXPECT_EQ(truth.ids[i], static_cast<VertexId>(i));
      EXPECT_TRUE(IsPoseOfKind(*graph.FindVertex(truth.ids[i]), kind));
    }
    // Odometry first, joining consecutive poses; then the loop closures.
    ASSERT_EQ(truth.odometry_factors, 399u);
    ASSERT_EQ(graph.factors().size(), truth.odometry_factors + truth.loop_closures);
    for (size_t i = 0; i < graph.factors().size(); ++i) {
      const Factor& factor = graph.factors()[i];
      EXPECT_EQ(factor.tag, kind == VertexKind::kSE2 ? "EDGE_SE2" : "EDGE_SE3:QUAT");
      if (i < truth.odometry_factors) {
        EXPECT_EQ(factor.vertices[1], factor.vertices[0] + 1);
      } else {
        EXPECT_GE(factor.vertices[1] - factor.vertices[0], 3);  // a loop reaches back
      }
    }
    // Noise-free measurements are the true relative poses; the estimate starts at the truth.
    EXPECT_LT(LargestMeasurementError(graph, truth, graph.factors().size()), 1e-7);
    for (int k = 0; k < AmbientSize(kind); ++k)
      EXPECT_EQ(graph.vertices()[0].estimate[k], truth.ground_truth[0][k]);
    if (world == World::kCorridor) {
      EXPECT_EQ(truth.loop_closures, 0u);
    } else {
      EXPECT_GT(truth.loop_closures, 20u);
    }
  }
}

TEST(SimulationTest, MeasurementNoiseMatchesTheInformation) {
  for (World world : kAllWorlds) {
    SCOPED_TRACE(WorldName(world));
    SimulatedGraph truth;
    const PoseGraph graph = testing::Simulated(Options(world, 600), &truth);
    // chi2 at the truth ~ chi2(factors * error_size).
    const double expected = (IsPlanarWorld(world) ? 3.0 : 6.0) * graph.factors().size();
    EXPECT_NEAR(Chi2AtGroundTruth(graph, truth), expected, 5.0 * std::sqrt(2.0 * expected));
  }
}

TEST(SimulationTest, SphereIsOnTheSphereWithLoopsOneRingDown) {
  SimulationOptions options = Options(World::kSphere, 80);
  options.poses_per_ring = 16;
  SimulatedGraph truth;
  const PoseGraph graph = testing::Simulated(options, &truth);
  EXPECT_EQ(truth.loop_closures, 80u - 16u);
  for (size_t i = truth.odometry_factors; i < graph.factors().size(); ++i) {
    EXPECT_EQ(graph.factors()[i].vertices[1] - graph.factors()[i].vertices[0], 16);
  }
  for (const auto& pose : truth.ground_truth) {
    EXPECT_NEAR(Eigen::Vector3d(pose[0], pose[1], pose[2]).norm(), 10.0, 1e-9);
    EXPECT_NEAR(Eigen::Map<const Eigen::Vector4d>(pose.data() + 3).norm(), 1.0, 1e-12);
  }
}

TEST(SimulationTest, LatticeWorldsStayOnTheirLattice) {
  for (World world : {World::kManhattan, World::kGrid3d}) {
    SCOPED_TRACE(WorldName(world));
    SimulationOptions options = Options(world, 500);
    options.scale = 3.0;
    SimulatedGraph truth;
    const PoseGraph graph = testing::Simulated(options, &truth);
    std::set<double> heights;
    for (const auto& pose : truth.ground_truth) {
      EXPECT_NEAR(std::remainder(pose[0], 3.0), 0.0, 1e-9);
      EXPECT_NEAR(std::remainder(pose[1], 3.0), 0.0, 1e-9);
      if (world == World::kManhattan) {
        EXPECT_NEAR(std::remainder(pose[2], M_PI / 2), 0.0, 1e-12);  // heading
      } else {
        EXPECT_NEAR(std::remainder(pose[2], 3.0), 0.0, 1e-9);
        heights.insert(pose[2]);
      }
    }
    if (world == World::kGrid3d) {
      EXPECT_GT(heights.size(), 2u);  // it climbs
    }
  }
}

TEST(SimulationTest, GarageHasFloorsJoinedByRampsAndLoopsOnEachFloor) {
  SimulationOptions options = Options(World::kGarage, 1000);
  options.levels = 4;
  SimulatedGraph truth;
  const PoseGraph graph = testing::Simulated(options, &truth);
  std::set<long> floors;  // poses at a whole floor height (3 m apart), the rest are on ramps
  for (const auto& pose : truth.ground_truth) {
    if (std::abs(std::remainder(pose[2], 3.0)) < 1e-9) floors.insert(std::lround(pose[2] / 3.0));
  }
  EXPECT_EQ(floors, (std::set<long>{0, 1, 2, 3}));
  std::set<long> floors_with_loops;
  for (size_t i = truth.odometry_factors; i < graph.factors().size(); ++i) {
    const double z = truth.ground_truth[graph.factors()[i].vertices[1]][2];
    floors_with_loops.insert(std::lround(z / 3.0));
  }
  EXPECT_EQ(floors_with_loops, floors);

  options.pose_count = 40;  // too small for four floors
  PoseGraph small(&BuiltinRegistry());
  const Status status = Simulate(options, &small, nullptr);
  EXPECT_FALSE(status.ok());
  EXPECT_THAT(status.message(), ::testing::HasSubstr("garage"));
}

TEST(SimulationTest, LoopProbabilityThinsTheLoopsAndOutliersAreAddedLast) {
  SimulationOptions options = Options(World::kManhattan, 800);
  PoseGraph all(&BuiltinRegistry()), none(&BuiltinRegistry()), half(&BuiltinRegistry()),
      noisy(&BuiltinRegistry());
  SimulatedGraph all_truth, none_truth, half_truth, noisy_truth;
  ASSERT_TRUE(Simulate(options, &all, &all_truth).ok());
  options.loop_probability = 0.0;
  ASSERT_TRUE(Simulate(options, &none, &none_truth).ok());
  options.loop_probability = 0.5;
  ASSERT_TRUE(Simulate(options, &half, &half_truth).ok());
  options.outlier_ratio = 0.2;
  ASSERT_TRUE(Simulate(options, &noisy, &noisy_truth).ok());

  EXPECT_EQ(none_truth.loop_closures, 0u);
  const double kept = static_cast<double>(half_truth.loop_closures) / all_truth.loop_closures;
  EXPECT_GT(kept, 0.35);
  EXPECT_LT(kept, 0.65);
  // Outliers: one in five closures, after the true ones, which they leave unchanged.
  EXPECT_EQ(noisy_truth.loop_closures, half_truth.loop_closures);
  const size_t expected_outliers = std::llround(half_truth.loop_closures * 0.2 / 0.8);
  ASSERT_EQ(noisy_truth.outlier_factors.size(), expected_outliers);
  const size_t first_outlier = noisy_truth.odometry_factors + noisy_truth.loop_closures;
  for (size_t i = 0; i < expected_outliers; ++i)
    EXPECT_EQ(noisy_truth.outlier_factors[i], first_outlier + i);
  ASSERT_EQ(noisy.factors().size(), first_outlier + expected_outliers);
  for (size_t i = 0; i < first_outlier; ++i) {
    EXPECT_EQ(noisy.factors()[i].measurement, half.factors()[i].measurement);
  }
  // Outliers are far from the truth they claim to measure; the true loops are not.
  int far = 0;
  for (size_t index : noisy_truth.outlier_factors) {
    const Factor& factor = noisy.factors()[index];
    const SE2 expected =
        SE2::FromArray(noisy_truth.ground_truth[factor.vertices[0]].data())
            .Between(SE2::FromArray(noisy_truth.ground_truth[factor.vertices[1]].data()));
    if ((SE2::FromArray(factor.measurement.data()).t - expected.t).norm() > 1.0) ++far;
  }
  EXPECT_GT(far, static_cast<int>(0.8 * expected_outliers));
  EXPECT_LT(LargestMeasurementError(noisy, noisy_truth, first_outlier), 0.5);
}

TEST(SimulationTest, SameSeedSameGraphOtherSeedOtherGraph) {
  for (World world : kAllWorlds) {
    SCOPED_TRACE(WorldName(world));
    SimulationOptions options = Options(world, 300);
    options.outlier_ratio = 0.1;
    PoseGraph a(&BuiltinRegistry()), b(&BuiltinRegistry()), c(&BuiltinRegistry());
    SimulatedGraph truth_a, truth_b, truth_c;
    ASSERT_TRUE(Simulate(options, &a, &truth_a).ok());
    ASSERT_TRUE(Simulate(options, &b, &truth_b).ok());
    options.seed = 2;
    ASSERT_TRUE(Simulate(options, &c, &truth_c).ok());
    ASSERT_EQ(a.factors().size(), b.factors().size());
    for (size_t i = 0; i < a.factors().size(); ++i) {
      EXPECT_EQ(a.factors()[i].vertices, b.factors()[i].vertices);
      EXPECT_EQ(a.factors()[i].measurement, b.factors()[i].measurement);
    }
    EXPECT_EQ(truth_a.ground_truth, truth_b.ground_truth);
    EXPECT_NE(a.factors()[1].measurement, c.factors()[1].measurement);
  }
}

TEST(SimulationTest, GroundTruthGraphHoldsTheTruePoses) {
  SimulatedGraph truth;
  const PoseGraph graph = testing::Simulated(Options(World::kGarage, 500), &truth);
  PoseGraph ground_truth(&BuiltinRegistry());
  ASSERT_TRUE(GroundTruthGraph(truth, &BuiltinRegistry(), &ground_truth).ok());
  ASSERT_EQ(ground_truth.vertices().size(), 500u);
  EXPECT_TRUE(ground_truth.factors().empty());
  for (size_t i = 0; i < truth.ids.size(); ++i) {
    const Vertex* vertex = ground_truth.FindVertex(truth.ids[i]);
    ASSERT_NE(vertex, nullptr);
    for (int k = 0; k < 7; ++k) EXPECT_DOUBLE_EQ(vertex->estimate[k], truth.ground_truth[i][k]);
  }
}

TEST(SimulationTest, WorldNamesRoundTrip) {
  testing::ExpectNamesRoundTrip<World>(
      ParseWorld, WorldName, std::vector<World>(std::begin(kAllWorlds), std::end(kAllWorlds)),
      "moon");
}

TEST(SimulationTest, RejectsBadOptionsAndNonEmptyGraphs) {
  // Each a default SimulationOptions with one bad value.
  const std::vector<std::function<void(SimulationOptions*)>> bad_values = {
      [](SimulationOptions* o) { o->pose_count = 1; },
      [](SimulationOptions* o) { o->pose_count = kMaxSimulatedPoses + 1; },
      [](SimulationOptions* o) { o->poses_per_ring = 1; },
      [](SimulationOptions* o) { o->levels = 0; },
      [](SimulationOptions* o) { o->scale = -1; },
      [](SimulationOptions* o) { o->translation_sigma = 0; },
      [](SimulationOptions* o) { o->rotation_sigma = std::nan(""); },
      [](SimulationOptions* o) { o->loop_probability = 1.5; },
      [](SimulationOptions* o) { o->outlier_ratio = 1.0; },
  };
  for (size_t i = 0; i < bad_values.size(); ++i) {
    SCOPED_TRACE("bad value " + std::to_string(i));
    SimulationOptions options;
    bad_values[i](&options);
    EXPECT_FALSE(options.Validate().ok());
    for (World world : kAllWorlds) {
      PoseGraph graph(&BuiltinRegistry());
      EXPECT_FALSE(Simulate(InWorld(world, options), &graph, nullptr).ok());
      EXPECT_TRUE(graph.vertices().empty());
    }
  }

  // Valid on its own, but asks for billions of outliers: an error, not an allocation failure.
  SimulationOptions o = Options(World::kManhattan, 300);
  o.outlier_ratio = 0.9999999999;
  PoseGraph greedy(&BuiltinRegistry());
  const Status greedy_status = Simulate(o, &greedy, nullptr);
  EXPECT_THAT(greedy_status.message(), ::testing::HasSubstr("outliers"));
  EXPECT_TRUE(greedy.vertices().empty());

  PoseGraph graph(&BuiltinRegistry());
  const double x[3] = {0, 0, 0};
  ASSERT_TRUE(graph.AddVertex(0, VertexKind::kSE2, x).ok());
  EXPECT_FALSE(Simulate(Options(World::kManhattan, 50), &graph, nullptr).ok());
  EXPECT_EQ(graph.vertices().size(), 1u);
}

}  // namespace
}  // namespace cairn
