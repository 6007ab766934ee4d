// Gauge with absolute priors (Optimize, FactorType::position_only): a full pose prior anchors its
// component (nothing held); position-only priors anchor it on >= 2 distinct vertices (SE2) or
// >= 3 (SE3); with fewer, only the gauge vertex's rotation is held, so the priors move the
// component's position instead of fighting a fixed vertex; FIX'd vertices stay constant.
// Graphs are chains with exact odometry whose estimates start in a wrong frame, priors come
// from the true poses: an anchored component must land on the truth with chi2 ~ 0.
#include <random>
#include <string>
#include <vector>

#include "builtin_test_util.h"
#include "cairn/core/pose.h"
#include "cairn/core/pose_graph.h"
#include "cairn/factors/pose_prior.h"
#include "cairn/factors/position_prior.h"
#include "cairn/solvers/optimizer.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"

namespace cairn {
namespace {

using testing::BuiltinRegistry;
using ::testing::ElementsAre;
using ::testing::IsEmpty;

// A planar chain with ids first..first+n-1, truth T_i, odometry T_i^-1 T_{i+1} (exact), and
// estimates G * T_i for a wrong frame G.
struct ChainSE2 {
  std::vector<SE2> truth;
  VertexId first = 0;
};

ChainSE2 AddChainSE2(PoseGraph* graph, VertexId first, int n, const SE2& wrong_frame) {
  ChainSE2 chain;
  chain.first = first;
  SE2 pose(2.0, -1.0, 0.3);
  for (int i = 0; i < n; ++i) {
    chain.truth.push_back(pose);
    double x[3];
    (wrong_frame * pose).ToArray(x);
    EXPECT_TRUE(graph->AddVertex(first + i, VertexKind::kSE2, x).ok());
    pose = pose * SE2(1.0, 0.2, 0.25 * ((i % 3) - 1));
  }
  for (int i = 0; i + 1 < n; ++i) {
    Factor odometry;
    odometry.tag = "EDGE_SE2";
    odometry.vertices = {first + i, first + i + 1};
    const SE2 z = chain.truth[i].Between(chain.truth[i + 1]);
    odometry.measurement = {z.t.x(), z.t.y(), z.theta};
    odometry.information = 100.0 * Eigen::Matrix3d::Identity();
    EXPECT_TRUE(graph->AddFactor(odometry).ok());
  }
  return chain;
}

void AddPositionPriorSE2(PoseGraph* graph, const ChainSE2& chain, int i) {
  Factor prior;
  prior.tag = kPositionPriorSE2Tag;
  prior.vertices = {chain.first + i};
  prior.measurement = {chain.truth[i].t.x(), chain.truth[i].t.y()};
  prior.information = Eigen::Matrix2d::Identity();
  ASSERT_TRUE(graph->AddFactor(prior).ok());
}

double MaxErrorToTruth(const PoseGraph& graph, const ChainSE2& chain) {
  double worst = 0.0;
  for (size_t i = 0; i < chain.truth.size(); ++i) {
    const double* x = graph.FindVertex(chain.first + i)->estimate.data();
    worst = std::max(worst, (Eigen::Vector2d(x[0], x[1]) - chain.truth[i].t).norm());
    worst = std::max(worst, std::abs(WrapAngle(x[2] - chain.truth[i].theta)));
  }
  return worst;
}

OptimizerSummary OptimizeOrFail(PoseGraph* graph) {
  OptimizerSummary summary;
  const Status status = Optimize(graph, OptimizerOptions(), &summary);
  EXPECT_TRUE(status.ok()) << status.ToString();
  EXPECT_TRUE(summary.converged) << summary.termination;
  return summary;
}

// Optimizes `graph` and expects the priors alone to hold the gauge (no vertex held constant) and
// the truth reached: chi2 ~ 0, every pose within 1e-6 of `chain`'s.
template <typename Chain>
void ExpectPriorsHoldTheGauge(PoseGraph* graph, const Chain& chain) {
  const OptimizerSummary summary = OptimizeOrFail(graph);
  EXPECT_THAT(summary.constant_vertices, IsEmpty());
  EXPECT_THAT(summary.rotation_constant_vertices, IsEmpty());
  EXPECT_LT(summary.final_chi2, 1e-12);
  EXPECT_LT(MaxErrorToTruth(*graph, chain), 1e-6);
}

const SE2 kWrongFrame(3.0, -4.0, 0.7);

TEST(PriorGaugeTest, FullPosePriorAnchorsItsComponent) {
  PoseGraph graph(&BuiltinRegistry());
  const ChainSE2 chain = AddChainSE2(&graph, 0, 6, kWrongFrame);
  Factor prior;
  prior.tag = kPosePriorSE2Tag;
  prior.vertices = {3};
  prior.measurement = {chain.truth[3].t.x(), chain.truth[3].t.y(), chain.truth[3].theta};
  prior.information = Eigen::Matrix3d::Identity();
  ASSERT_TRUE(graph.AddFactor(prior).ok());
  ExpectPriorsHoldTheGauge(&graph, chain);
}

TEST(PriorGaugeTest, OnePositionPriorHoldsOnlyTheGaugeRotation) {
  PoseGraph graph(&BuiltinRegistry());
  const ChainSE2 chain = AddChainSE2(&graph, 0, 6, kWrongFrame);
  AddPositionPriorSE2(&graph, chain, 4);
  AddPositionPriorSE2(&graph, chain, 4);  // a second prior on the same vertex adds no rotation
  const PoseGraph before = graph;
  const OptimizerSummary summary = OptimizeOrFail(&graph);
  EXPECT_THAT(summary.constant_vertices, IsEmpty());
  EXPECT_THAT(summary.rotation_constant_vertices, ElementsAre(0));
  // The gauge vertex kept its heading bit for bit but moved: the chain was translated onto the
  // prior (a fully fixed vertex 0 would leave chi2 > 0 and vertex 4 off the prior).
  EXPECT_EQ(graph.FindVertex(0)->estimate[2], before.FindVertex(0)->estimate[2]);
  EXPECT_GT((Eigen::Vector2d(graph.FindVertex(0)->estimate.data()) -
             Eigen::Vector2d(before.FindVertex(0)->estimate.data()))
                .norm(),
            1.0);
  EXPECT_LT(summary.final_chi2, 1e-12);
  const double* x4 = graph.FindVertex(4)->estimate.data();
  EXPECT_NEAR((Eigen::Vector2d(x4[0], x4[1]) - chain.truth[4].t).norm(), 0.0, 1e-6);
  // The heading is the wrong frame's: not recoverable from one position.
  EXPECT_NEAR(WrapAngle(x4[2] - chain.truth[4].theta), kWrongFrame.theta, 1e-6);
}

TEST(PriorGaugeTest, PositionPriorsOnTwoPlanarVerticesAnchor) {
  PoseGraph graph(&BuiltinRegistry());
  const ChainSE2 chain = AddChainSE2(&graph, 0, 6, kWrongFrame);
  AddPositionPriorSE2(&graph, chain, 1);
  AddPositionPriorSE2(&graph, chain, 5);
  ExpectPriorsHoldTheGauge(&graph, chain);  // rotation recovered too
}

TEST(PriorGaugeTest, EachComponentByItsOwnPriors) {
  PoseGraph graph(&BuiltinRegistry());
  const ChainSE2 none = AddChainSE2(&graph, 0, 4, kWrongFrame);
  const ChainSE2 one = AddChainSE2(&graph, 10, 4, kWrongFrame);
  const ChainSE2 two = AddChainSE2(&graph, 20, 4, kWrongFrame);
  const ChainSE2 fixed = AddChainSE2(&graph, 30, 4, kWrongFrame);
  AddPositionPriorSE2(&graph, one, 2);
  AddPositionPriorSE2(&graph, two, 0);
  AddPositionPriorSE2(&graph, two, 3);
  AddPositionPriorSE2(&graph, fixed, 1);
  ASSERT_TRUE(graph.SetFixed(32, true).ok());
  const OptimizerSummary summary = OptimizeOrFail(&graph);
  EXPECT_EQ(summary.components, 4);
  EXPECT_THAT(summary.constant_vertices, ElementsAre(0, 32));
  EXPECT_THAT(summary.rotation_constant_vertices, ElementsAre(10));
  EXPECT_LT(MaxErrorToTruth(graph, two), 1e-6);
  EXPECT_GT(MaxErrorToTruth(graph, none), 1.0);  // left in its wrong frame
}

// SE3: a chain that turns about two axes, so three of its positions are not collinear.
struct ChainSE3 {
  std::vector<SE3> truth;
};

ChainSE3 AddChainSE3(PoseGraph* graph, int n) {
  ChainSE3 chain;
  const SE3 wrong_frame(
      Eigen::Vector3d(1, -2, 3),
      Eigen::Quaterniond(Eigen::AngleAxisd(0.6, Eigen::Vector3d(1, 2, 3).normalized())));
  SE3 pose;
  const SE3 step(
      Eigen::Vector3d(1.0, 0.1, 0.05),
      Eigen::Quaterniond(Eigen::AngleAxisd(0.3, Eigen::Vector3d(0.2, 0.5, 1).normalized())));
  for (int i = 0; i < n; ++i) {
    chain.truth.push_back(pose);
    double x[7];
    (wrong_frame * pose).ToArray(x);
    EXPECT_TRUE(graph->AddVertex(i, VertexKind::kSE3, x).ok());
    pose = pose * step;
  }
  for (int i = 0; i + 1 < n; ++i) {
    Factor odometry;
    odometry.tag = "EDGE_SE3:QUAT";
    odometry.vertices = {i, i + 1};
    odometry.measurement.resize(7);
    chain.truth[i].Between(chain.truth[i + 1]).ToArray(odometry.measurement.data());
    odometry.information = 100.0 * Eigen::Matrix<double, 6, 6>::Identity();
    EXPECT_TRUE(graph->AddFactor(odometry).ok());
  }
  return chain;
}

void AddPositionPriorSE3(PoseGraph* graph, const ChainSE3& chain, int i) {
  Factor prior;
  prior.tag = kPositionPriorSE3Tag;
  prior.vertices = {i};
  prior.measurement = {chain.truth[i].t.x(), chain.truth[i].t.y(), chain.truth[i].t.z()};
  prior.information = Eigen::Matrix3d::Identity();
  ASSERT_TRUE(graph->AddFactor(prior).ok());
}

double MaxErrorToTruth(const PoseGraph& graph, const ChainSE3& chain) {
  double worst = 0.0;
  for (size_t i = 0; i < chain.truth.size(); ++i) {
    const SE3 x = SE3::FromArray(graph.FindVertex(i)->estimate.data());
    worst = std::max(worst, (x.t - chain.truth[i].t).norm());
    worst = std::max(worst, x.q.angularDistance(chain.truth[i].q));
  }
  return worst;
}

TEST(PriorGaugeTest, SE3NeedsPositionPriorsOnThreeVertices) {
  PoseGraph two(&BuiltinRegistry());
  const ChainSE3 chain = AddChainSE3(&two, 7);
  AddPositionPriorSE3(&two, chain, 2);
  AddPositionPriorSE3(&two, chain, 6);
  PoseGraph three = two;
  AddPositionPriorSE3(&three, chain, 4);

  const PoseGraph before = two;
  const OptimizerSummary held = OptimizeOrFail(&two);
  EXPECT_THAT(held.constant_vertices, IsEmpty());
  EXPECT_THAT(held.rotation_constant_vertices, ElementsAre(0));
  for (int k = 3; k < 7; ++k)
    EXPECT_EQ(two.FindVertex(0)->estimate[k], before.FindVertex(0)->estimate[k]);

  ExpectPriorsHoldTheGauge(&three, chain);
}

TEST(PriorGaugeTest, RegistryRejectsPositionOnlyOnNonAbsoluteOrBinaryTypes) {
  FactorRegistry registry;
  FactorType type = *BuiltinRegistry().Find(kPositionPriorSE2Tag);
  type.tag = "MY_XY";
  type.is_absolute = false;
  EXPECT_FALSE(registry.Register(type).ok());
  type.is_absolute = true;
  type.vertex_types = {kVertexSE2Tag, kVertexSE2Tag};
  EXPECT_FALSE(registry.Register(type).ok());
  type.vertex_types = {kVertexSE2Tag};
  EXPECT_TRUE(registry.Register(type).ok());
}

}  // namespace
}  // namespace cairn
