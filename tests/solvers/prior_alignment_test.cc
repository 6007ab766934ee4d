// AlignToAbsolutePriors: a simulated map moved far off by a rigid transform comes back onto its
// priors (positions on enough vertices: a rigid fit; one full pose prior: made exact; one
// position: translated); FIX'd components and components without priors stay; relative poses
// never change.
#include "cairn/solvers/prior_alignment.h"

#include <cmath>
#include <vector>

#include "builtin_test_util.h"
#include "cairn/core/pose.h"
#include "cairn/factors/pose_prior.h"
#include "cairn/factors/position_prior.h"
#include "cairn/toolkit/simulation.h"
#include "gtest/gtest.h"

namespace cairn {
namespace {

// A simulated graph whose estimates are the ground truth moved by a far rigid transform.
struct MovedWorld {
  PoseGraph graph{&testing::BuiltinRegistry()};
  SimulatedGraph truth;
};

enum class Prior { kPosition, kFullPose };

// A prior on truth vertex `index`: its true position, or its whole true pose.
void AddTruePrior(MovedWorld* world, size_t index, Prior kind) {
  const bool full = kind == Prior::kFullPose;
  Factor prior;
  prior.vertices = {world->truth.ids[index]};
  const double* x = world->truth.ground_truth[index].data();
  const bool planar = world->truth.kind == VertexKind::kSE2;
  prior.tag = planar ? (full ? kPosePriorSE2Tag : kPositionPriorSE2Tag)
                     : (full ? kPosePriorSE3Tag : kPositionPriorSE3Tag);
  const int size = full ? (planar ? 3 : 7) : (planar ? 2 : 3);
  prior.measurement.assign(x, x + size);
  const int error = full ? (planar ? 3 : 6) : size;
  prior.information = Eigen::MatrixXd::Identity(error, error);
  ASSERT_TRUE(world->graph.AddFactor(prior).ok());
}

// `world` simulated and moved far off, with a prior of `kind` on each truth vertex of `priors`.
void MakeMovedWorld(World world, const std::vector<size_t>& priors, Prior kind, MovedWorld* out) {
  SimulationOptions options;
  options.world = world;
  options.pose_count = 120;
  ASSERT_TRUE(Simulate(options, &out->graph, &out->truth).ok());
  for (size_t i = 0; i < out->truth.ids.size(); ++i) {
    std::array<double, kMaxVertexAmbientSize> moved{};
    const double* x = out->truth.ground_truth[i].data();
    if (out->truth.kind == VertexKind::kSE2) {
      (SE2(250.0, -80.0, 2.0) * SE2::FromArray(x)).ToArray(moved.data());
    } else {
      const SE3 far(
          Eigen::Vector3d(250.0, -80.0, 30.0),
          Eigen::Quaterniond(Eigen::AngleAxisd(2.0, Eigen::Vector3d(1, 2, 3).normalized())));
      (far * SE3::FromArray(x)).ToArray(moved.data());
    }
    ASSERT_TRUE(out->graph.SetEstimate(out->truth.ids[i], moved.data()).ok());
  }
  for (size_t index : priors) ASSERT_NO_FATAL_FAILURE(AddTruePrior(out, index, kind));
}

// Aligns the world's graph onto its priors; a failure fails the test.
PriorAlignmentReport Align(MovedWorld* world) {
  PriorAlignmentReport report;
  const Status status = AlignToAbsolutePriors(&world->graph, &report);
  EXPECT_TRUE(status.ok()) << status.ToString();
  return report;
}

// Largest distance between a vertex's estimated and true position.
double WorstPositionError(const MovedWorld& world) {
  double worst = 0.0;
  const int d = world.truth.kind == VertexKind::kSE2 ? 2 : 3;
  for (size_t i = 0; i < world.truth.ids.size(); ++i) {
    const double* x = world.graph.FindVertex(world.truth.ids[i])->estimate.data();
    double squared = 0.0;
    for (int k = 0; k < d; ++k) squared += std::pow(x[k] - world.truth.ground_truth[i][k], 2);
    worst = std::max(worst, std::sqrt(squared));
  }
  return worst;
}

TEST(PriorAlignmentTest, PositionsOnThreeVerticesGiveTheRigidFitSE3) {
  MovedWorld world;
  ASSERT_NO_FATAL_FAILURE(MakeMovedWorld(World::kSphere, {5, 60, 110}, Prior::kPosition, &world));
  ASSERT_GT(WorstPositionError(world), 100.0);
  const PriorAlignmentReport report = Align(&world);
  EXPECT_EQ(report.rigid, 1);
  EXPECT_LT(WorstPositionError(world), 1e-9);
}

TEST(PriorAlignmentTest, PositionsOnTwoVerticesGiveTheRigidFitSE2) {
  MovedWorld world;
  ASSERT_NO_FATAL_FAILURE(MakeMovedWorld(World::kManhattan, {3, 100}, Prior::kPosition, &world));
  const PriorAlignmentReport report = Align(&world);
  EXPECT_EQ(report.rigid, 1);
  EXPECT_LT(WorstPositionError(world), 1e-9);
  // The headings turned with the map.
  const double* x = world.graph.FindVertex(world.truth.ids[50])->estimate.data();
  EXPECT_NEAR(WrapAngle(x[2] - world.truth.ground_truth[50][2]), 0.0, 1e-9);
}

TEST(PriorAlignmentTest, OneFullPosePriorIsMadeExact) {
  MovedWorld world;
  ASSERT_NO_FATAL_FAILURE(MakeMovedWorld(World::kSphere, {40}, Prior::kFullPose, &world));
  const PriorAlignmentReport report = Align(&world);
  EXPECT_EQ(report.pose, 1);
  EXPECT_LT(WorstPositionError(world), 1e-9);
}

TEST(PriorAlignmentTest, OnePositionOnlyTranslates) {
  MovedWorld world;
  ASSERT_NO_FATAL_FAILURE(MakeMovedWorld(World::kManhattan, {30}, Prior::kPosition, &world));
  const double heading_before = world.graph.FindVertex(world.truth.ids[30])->estimate[2];
  const PriorAlignmentReport report = Align(&world);
  EXPECT_EQ(report.translated, 1);
  const double* x = world.graph.FindVertex(world.truth.ids[30])->estimate.data();
  EXPECT_NEAR(x[0], world.truth.ground_truth[30][0], 1e-9);
  EXPECT_NEAR(x[1], world.truth.ground_truth[30][1], 1e-9);
  EXPECT_DOUBLE_EQ(x[2], heading_before);
}

// Three positions on one line leave the roll about it open: the mean offset only, unless a full
// pose prior is there too.
TEST(PriorAlignmentTest, CollinearPositionsTranslateOrUseAFullPrior) {
  PoseGraph graph(&testing::BuiltinRegistry());
  for (int i = 0; i < 3; ++i) {
    const double pose[7] = {static_cast<double>(i), 0, 0, 0, 0, 0, 1};
    ASSERT_TRUE(graph.AddVertex(i, VertexKind::kSE3, pose).ok());
  }
  for (int i = 0; i < 2; ++i) {
    ASSERT_TRUE(graph
                    .AddFactor(MakeFactor("EDGE_SE3:QUAT", {i, i + 1}, {1, 0, 0, 0, 0, 0, 1},
                                          Eigen::MatrixXd::Identity(6, 6)))
                    .ok());
  }
  for (int i = 0; i < 3; ++i) {
    ASSERT_TRUE(graph
                    .AddFactor(MakeFactor(kPositionPriorSE3Tag, {i}, {10.0 + i, 5, 0},
                                          Eigen::MatrixXd::Identity(3, 3)))
                    .ok());
  }
  PoseGraph with_pose = graph;
  PriorAlignmentReport report;
  ASSERT_TRUE(AlignToAbsolutePriors(&graph, &report).ok());
  EXPECT_EQ(report.translated, 1);
  EXPECT_NEAR(graph.FindVertex(2)->estimate[0], 12.0, 1e-12);
  EXPECT_NEAR(graph.FindVertex(2)->estimate[1], 5.0, 1e-12);
  EXPECT_DOUBLE_EQ(graph.FindVertex(2)->estimate[6], 1.0);  // rotation untouched

  const Factor pose = MakeFactor(kPosePriorSE3Tag, {0},
                                 {0, 0, 0, 0, 0, std::sin(0.5), std::cos(0.5)},  // yawed by 1 rad
                                 Eigen::MatrixXd::Identity(6, 6));
  ASSERT_TRUE(with_pose.AddFactor(pose).ok());
  ASSERT_TRUE(AlignToAbsolutePriors(&with_pose, &report).ok());
  EXPECT_EQ(report.pose, 1);
  EXPECT_NEAR(with_pose.FindVertex(1)->estimate[0], std::cos(1.0), 1e-12);
  EXPECT_NEAR(with_pose.FindVertex(1)->estimate[1], std::sin(1.0), 1e-12);
}

TEST(PriorAlignmentTest, FixedComponentsAndComponentsWithoutPriorsStay) {
  MovedWorld world;
  ASSERT_NO_FATAL_FAILURE(MakeMovedWorld(World::kManhattan, {3, 100}, Prior::kPosition, &world));
  ASSERT_TRUE(world.graph.SetFixed(world.truth.ids[0], true).ok());
  const PoseGraph before = world.graph;
  PriorAlignmentReport report = Align(&world);
  EXPECT_EQ(report.rigid + report.pose + report.translated, 0);
  for (size_t i = 0; i < before.vertices().size(); ++i) {
    EXPECT_EQ(world.graph.vertices()[i].estimate, before.vertices()[i].estimate);
  }
  MovedWorld unanchored;
  ASSERT_NO_FATAL_FAILURE(MakeMovedWorld(World::kSphere, {}, Prior::kPosition, &unanchored));
  const PoseGraph untouched = unanchored.graph;
  report = Align(&unanchored);
  EXPECT_EQ(report.rigid + report.pose + report.translated, 0);
  EXPECT_EQ(unanchored.graph.vertices()[7].estimate, untouched.vertices()[7].estimate);
}

TEST(PriorAlignmentTest, RegistryRejectsPredictAbsoluteOnARelativeFactor) {
  FactorRegistry registry;
  FactorType type = *testing::BuiltinRegistry().Find("EDGE_SE2");
  type.tag = "EDGE_SE2_COPY";
  type.predict_absolute = [](const Factor&, double*) {};
  const Status status = registry.Register(type);
  testing::ExpectError(status, Status::Code::kInvalidArgument, "predict_absolute");
}

}  // namespace
}  // namespace cairn
