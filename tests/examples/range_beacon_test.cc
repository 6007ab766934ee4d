// The custom variable type of examples/range_beacon (VERTEX_BEACON) and its range factor
// (EDGE_SE2_RANGE): residuals against a direct computation and Jacobians against numeric
// differentiation, registration and a write-read round trip of both tags, and beacon_walk.g2o
// (written by examples/range_beacon/make_beacon_walk.cc) optimized with them registered in code
// and loaded as the plugin: the beacons and the bent trajectory come back to their true places,
// which odometry alone cannot do.
#include "range_beacon.h"

#include <algorithm>
#include <cmath>
#include <memory>
#include <random>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include <ceres/cost_function.h>
#include <Eigen/Core>

#include "builtin_test_util.h"
#include "cairn/core/factor_plugin.h"
#include "cairn/core/graph_io.h"
#include "cairn/core/manifolds.h"
#include "cairn/solvers/optimizer.h"
#include "cost_test_util.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"

namespace cairn {
namespace {

using cairn_examples::kBeaconTag;
using cairn_examples::kRangeTag;
using ::testing::ElementsAre;
using ::testing::HasSubstr;
using testing::Uniform;

TEST(RangeBeaconTest, ResidualsAndJacobiansAtRandomStates) {
  std::mt19937 rng(99);
  const SE2Manifold se2;
  const std::vector<const ceres::Manifold*> manifolds = {&se2, nullptr};
  for (int trial = 0; trial < 100; ++trial) {
    SCOPED_TRACE("trial " + std::to_string(trial));
    const double pose[3] = {Uniform(&rng, -10, 10), Uniform(&rng, -10, 10),
                            Uniform(&rng, -M_PI, M_PI)};
    const double beacon[2] = {Uniform(&rng, -10, 10), Uniform(&rng, -10, 10)};
    const double range = Uniform(&rng, 0, 20), information = Uniform(&rng, 0.5, 100);
    const std::unique_ptr<ceres::CostFunction> cost =
        cairn_examples::MakeRangeCost(range, information);
    const double residual = testing::Residual(*cost, {pose, beacon})[0];
    const double expected =
        std::sqrt(information) * (std::hypot(beacon[0] - pose[0], beacon[1] - pose[1]) - range);
    EXPECT_NEAR(residual, expected, 1e-12 * (1.0 + std::abs(expected)));
    // Ridders' differences from Ceres' default first step (1e-2 of the value) come out up to
    // 1e-3 wrong for this cost at some states (central differences and smaller first steps
    // agree with the analytic Jacobian to 1e-9); a smaller first step keeps the reference exact.
    testing::ExpectJacobiansMatchNumeric(*cost, manifolds, {pose, beacon}, 1e-3);
  }
}

TEST(RangeBeaconTest, RegistersAndRoundTripsBothTags) {
  FactorRegistry registry;
  ASSERT_NO_FATAL_FAILURE(
      testing::RegisterOverBuiltinsOnce(cairn_examples::RegisterRangeBeacon, &registry));
  PoseGraph graph(&registry);
  ASSERT_TRUE(testing::ReadsInto(
      "VERTEX_SE2 0 0 0 0\nVERTEX_BEACON 7 3 4\nEDGE_SE2_RANGE 0 7 5.5 4\n", &graph));
  EXPECT_EQ(graph.FindVertex(7)->tag, kBeaconTag);
  double chi2 = 0.0;
  ASSERT_TRUE(ComputeChi2(graph, &chi2).ok());
  EXPECT_NEAR(chi2, 4 * 0.25, 1e-12);  // (5 - 5.5)^2 * 4
  // Estimates changed in code are written in the default layouts and read back the same.
  const double moved[2] = {6, 8};
  ASSERT_TRUE(graph.SetEstimate(7, moved).ok());
  Factor range = graph.factors()[0];
  range.source_text.clear();
  PoseGraph built(&registry);
  for (const Vertex& vertex : graph.vertices()) ASSERT_TRUE(built.AddVertex(vertex).ok());
  ASSERT_TRUE(built.AddFactor(range).ok());
  std::ostringstream written;
  WriteG2oToStream(built, written);
  EXPECT_EQ(written.str(), "VERTEX_SE2 0 0 0 0\nVERTEX_BEACON 7 6 8\nEDGE_SE2_RANGE 0 7 5.5 4\n");
  PoseGraph bad(&registry);
  EXPECT_THAT(
      testing::ReadText("VERTEX_SE2 0 0 0 0\nVERTEX_SE2 7 3 4 0\nEDGE_SE2_RANGE 0 7 5 1\n", &bad)
          .message(),
      HasSubstr("EDGE_SE2_RANGE needs a beacon vertex, but vertex 7 is SE2"));
}

// beacon_walk.g2o's ground truth: pose k of the 4 m x 4 m square walked in 1 m steps from (0, 0)
// along +x, a 90 degree left turn at every corner (poses 4, 8, 12), and the three beacons.
Eigen::Vector3d TruePose(int k) {
  const Eigen::Vector2d corners[4] = {{0, 0}, {4, 0}, {4, 4}, {0, 4}};
  const Eigen::Vector2d directions[4] = {{1, 0}, {0, 1}, {-1, 0}, {0, -1}};
  const Eigen::Vector2d position = corners[k / 4] + (k % 4) * directions[k / 4];
  return {position.x(), position.y(), std::remainder(M_PI / 2 * (k / 4), 2 * M_PI)};
}

const std::vector<std::pair<VertexId, Eigen::Vector2d>>& TrueBeacons() {
  static const std::vector<std::pair<VertexId, Eigen::Vector2d>> beacons = {
      {100, {2, -1.5}}, {101, {5.5, 2.5}}, {102, {-1, 3.5}}};
  return beacons;
}

// Largest distance of the poses from their true places.
double TrajectoryError(const PoseGraph& graph) {
  double error = 0.0;
  for (int k = 0; k < 16; ++k) {
    const double* x = graph.FindVertex(k)->estimate.data();
    error = std::max(error, (Eigen::Vector2d(x[0], x[1]) - TruePose(k).head<2>()).norm());
  }
  return error;
}

double BeaconError(const PoseGraph& graph) {
  double error = 0.0;
  for (const auto& [id, position] : TrueBeacons()) {
    const double* x = graph.FindVertex(id)->estimate.data();
    error = std::max(error, (Eigen::Vector2d(x[0], x[1]) - position).norm());
  }
  return error;
}

// Reads beacon_walk.g2o into `graph` (with its registry) and optimizes it.
void OptimizeBeaconWalk(const ReadOptions& options, PoseGraph* graph, OptimizerSummary* summary) {
  const Status read =
      ReadGraph(CAIRN_BEACON_WALK_FILE, GraphFormat::kAuto, options, graph, nullptr);
  ASSERT_TRUE(read.ok()) << read.ToString();
  const Status optimized = Optimize(graph, OptimizerOptions(), summary);
  ASSERT_TRUE(optimized.ok()) << optimized.ToString();
}

// The file's noise (zero-mean, sigma 1 cm for ranges, the marker and the odometry's translation,
// 0.1 rad for its heading) makes the largest posterior standard deviation of any pose or beacon
// position 1.3 cm (largest axis, linearized at the truth): 0.1 m is over 7 sigma, so the bound
// holds for any likely draw of the noise, not just this file's.
constexpr double kBound = 0.1;

TEST(RangeBeaconTest, RangesStraightenTheWalkAndFindTheBeacons) {
  FactorRegistry registry;
  ASSERT_TRUE(RegisterBuiltinFactors(&registry).ok());
  ASSERT_TRUE(cairn_examples::RegisterRangeBeacon(&registry).ok());
  PoseGraph guess(&registry);
  ASSERT_TRUE(
      ReadGraph(CAIRN_BEACON_WALK_FILE, GraphFormat::kAuto, ReadOptions(), &guess, nullptr).ok());
  // Dead reckoning at 0.1 rad per step bends the square by more than 3 times the bound (in 99% of
  // draws; 1.3 m typically); each beacon's guess is 0.75 m off.
  EXPECT_GT(TrajectoryError(guess), 3 * kBound);
  EXPECT_GT(BeaconError(guess), 0.5);

  // The noise is what the information says: at the truth, chi2 is a draw of chi-square with 95
  // degrees of freedom (15 odometry factors x 3, 48 ranges, the marker's 2), inside its 0.1% and
  // 99.9% quantiles (58, 143). A bias (a turn the odometry always overstates) fails this.
  PoseGraph truth(&registry);
  ASSERT_TRUE(
      ReadGraph(CAIRN_BEACON_WALK_FILE, GraphFormat::kAuto, ReadOptions(), &truth, nullptr).ok());
  for (int k = 0; k < 16; ++k) ASSERT_TRUE(truth.SetEstimate(k, TruePose(k).data()).ok());
  for (const auto& [id, position] : TrueBeacons())
    ASSERT_TRUE(truth.SetEstimate(id, position.data()).ok());
  double chi2_at_truth = 0.0;
  ASSERT_TRUE(ComputeChi2(truth, &chi2_at_truth).ok());
  EXPECT_GT(chi2_at_truth, 58.0);
  EXPECT_LT(chi2_at_truth, 143.0);

  PoseGraph graph(&registry);
  OptimizerSummary summary;
  ASSERT_NO_FATAL_FAILURE(OptimizeBeaconWalk(ReadOptions(), &graph, &summary));
  EXPECT_TRUE(summary.converged) << summary.termination;
  EXPECT_EQ(summary.vertices, 19);
  EXPECT_EQ(summary.factors, 15 + 1 + 48);
  EXPECT_THAT(summary.constant_vertices, ElementsAre(0));  // the dock, FIX'd (not a beacon)
  EXPECT_LE(summary.final_chi2, chi2_at_truth);
  EXPECT_LT(TrajectoryError(graph), kBound);
  EXPECT_LT(BeaconError(graph), kBound);

  // Without the types (their lines skipped) the odometry and the marker (which pins pose 8 only)
  // leave the walk bent beyond the bound (in 99% of draws; 0.7 m typically).
  ReadOptions skip;
  skip.skip_unknown_tags = true;
  PoseGraph odometry_only(&testing::BuiltinRegistry());
  OptimizerSummary odometry_summary;
  ASSERT_NO_FATAL_FAILURE(OptimizeBeaconWalk(skip, &odometry_only, &odometry_summary));
  EXPECT_EQ(odometry_only.vertices().size(), 16u);
  EXPECT_GT(TrajectoryError(odometry_only), kBound);
}

#ifdef CAIRN_RANGE_BEACON_PLUGIN

TEST(RangeBeaconPluginTest, LoadsTheVariableAndTheFactorAndOptimizesLikeInCode) {
  FactorRegistry in_code;
  ASSERT_TRUE(RegisterBuiltinFactors(&in_code).ok());
  ASSERT_TRUE(cairn_examples::RegisterRangeBeacon(&in_code).ok());
  PoseGraph expected(&in_code);
  OptimizerSummary expected_summary;
  ASSERT_NO_FATAL_FAILURE(OptimizeBeaconWalk(ReadOptions(), &expected, &expected_summary));

  FactorRegistry registry;
  ASSERT_TRUE(RegisterBuiltinFactors(&registry).ok());
  std::vector<std::string> tags;
  const Status loaded = LoadFactorPlugin(CAIRN_RANGE_BEACON_PLUGIN, &registry, &tags);
  ASSERT_TRUE(loaded.ok()) << loaded.ToString();
  EXPECT_THAT(tags, ElementsAre(kBeaconTag, kRangeTag));
  ASSERT_NE(registry.FindVariable(kBeaconTag), nullptr);
  EXPECT_EQ(registry.FindVariable(kBeaconTag)->name, "beacon");
  PoseGraph graph(&registry);
  OptimizerSummary summary;
  ASSERT_NO_FATAL_FAILURE(OptimizeBeaconWalk(ReadOptions(), &graph, &summary));
  EXPECT_LT(BeaconError(graph), kBound);
  EXPECT_NEAR(summary.final_chi2, expected_summary.final_chi2, 1e-9 * expected_summary.final_chi2);
  // Loaded twice: the variable tag clashes, nothing changes.
  const Status again = LoadFactorPlugin(CAIRN_RANGE_BEACON_PLUGIN, &registry);
  EXPECT_THAT(again.message(), HasSubstr("is already registered"));
}

#endif  // CAIRN_RANGE_BEACON_PLUGIN

}  // namespace
}  // namespace cairn
