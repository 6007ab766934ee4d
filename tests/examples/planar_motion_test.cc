// The custom factor of examples/custom_factor (planar-motion constraint, EDGE_SE3_PLANAR):
// residuals against an independent computation (Eigen isometries) and Jacobians with
// ceres::GradientChecker through the SE3 manifold at many random states; write-read round
// trip of its tag; and planar_loop.g2o optimized with it registered in code and loaded as the
// plugin: the poses come back to the floor (and stay off it without the factor).
#include "planar_motion.h"

#include <algorithm>
#include <cmath>
#include <memory>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include <ceres/cost_function.h>
#include <Eigen/Geometry>

#include "builtin_test_util.h"
#include "cairn/core/factor_plugin.h"
#include "cairn/core/graph_io.h"
#include "cairn/core/manifolds.h"
#include "cairn/core/pose.h"
#include "cairn/solvers/optimizer.h"
#include "cost_test_util.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"

namespace cairn {
namespace {

using cairn_examples::kPlanarMotionTag;
using ::testing::HasSubstr;
using testing::RandomQuaternion;
using testing::Uniform;

// The error as planar_motion_error.h defines it, from isometries: [D.t.z, (D.R e_z).x, .y].
Eigen::Vector3d ExpectedError(const double* a, const double* b) {
  const auto isometry = [](const double* x) {
    Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
    pose.linear() = Eigen::Quaterniond(x[6], x[3], x[4], x[5]).normalized().toRotationMatrix();
    pose.translation() = Eigen::Vector3d(x[0], x[1], x[2]);
    return pose;
  };
  const Eigen::Isometry3d d = isometry(a).inverse() * isometry(b);
  const Eigen::Vector3d up = d.linear().col(2);
  return Eigen::Vector3d(d.translation().z(), up.x(), up.y());
}

void RandomPose(std::mt19937* rng, double* x) {
  for (int i = 0; i < 3; ++i) x[i] = Uniform(rng, -10, 10);
  const Eigen::Quaterniond q = RandomQuaternion(rng);
  x[3] = q.x();
  x[4] = q.y();
  x[5] = q.z();
  x[6] = q.w();
}

TEST(PlanarMotionTest, ResidualsAndJacobiansAtRandomStates) {
  std::mt19937 rng(4242);
  const SE3Manifold manifold;
  const std::vector<const ceres::Manifold*> manifolds = {&manifold, &manifold};
  for (int trial = 0; trial < 60; ++trial) {
    SCOPED_TRACE("trial " + std::to_string(trial));
    double a[7], b[7];
    RandomPose(&rng, a);
    RandomPose(&rng, b);
    const Eigen::Matrix3d information = testing::RandomInformation(3, &rng, 3.0);
    const std::unique_ptr<ceres::CostFunction> cost =
        cairn_examples::MakePlanarMotionCost(information);
    ASSERT_EQ(cost->num_residuals(), 3);
    ASSERT_EQ(cost->parameter_block_sizes(), (std::vector<int32_t>{7, 7}));
    testing::ExpectWeightedError(testing::Residual(*cost, {a, b}), ExpectedError(a, b),
                                 information);
    testing::ExpectJacobiansMatchNumeric(*cost, manifolds, {a, b});
  }
}

TEST(PlanarMotionTest, ZeroOnTheFloorAndMeasuresHeightAndTilt) {
  const Eigen::Matrix3d identity = Eigen::Matrix3d::Identity();
  const std::unique_ptr<ceres::CostFunction> cost = cairn_examples::MakePlanarMotionCost(identity);
  // b: 3 m ahead, 2 m left, turned 1 rad: on the floor, whatever a's heading.
  const SE3 a(Eigen::Vector3d(1, 2, 0.5),
              Eigen::Quaterniond(Eigen::AngleAxisd(0.7, Eigen::Vector3d::UnitZ())));
  const SE3 on_floor =
      a * SE3(Eigen::Vector3d(3, 2, 0),
              Eigen::Quaterniond(Eigen::AngleAxisd(1.0, Eigen::Vector3d::UnitZ())));
  // 0.1 m higher and pitched 0.2 rad nose up (a negative rotation about y).
  const SE3 off_floor =
      a * SE3(Eigen::Vector3d(3, 2, 0.1),
              Eigen::Quaterniond(Eigen::AngleAxisd(-0.2, Eigen::Vector3d::UnitY())));
  double xa[7], xb[7], xc[7];
  a.ToArray(xa);
  on_floor.ToArray(xb);
  off_floor.ToArray(xc);
  Eigen::Vector3d residual;
  const double* flat[2] = {xa, xb};
  ASSERT_TRUE(cost->Evaluate(flat, residual.data(), nullptr));
  EXPECT_NEAR(residual.norm(), 0.0, 1e-12);
  const double* tilted[2] = {xa, xc};
  ASSERT_TRUE(cost->Evaluate(tilted, residual.data(), nullptr));
  EXPECT_NEAR(residual[0], 0.1, 1e-12);
  EXPECT_NEAR(residual[1], -std::sin(0.2), 1e-12);  // up axis tips backwards
  EXPECT_NEAR(residual[2], 0.0, 1e-12);
}

TEST(PlanarMotionTest, RegistersAndRoundTripsItsTag) {
  FactorRegistry registry;
  ASSERT_NO_FATAL_FAILURE(
      testing::RegisterOverBuiltinsOnce(cairn_examples::RegisterPlanarMotionFactor, &registry));
  const std::string text =
      "VERTEX_SE3:QUAT 0 0 0 0 0 0 0 1\n"
      "VERTEX_SE3:QUAT 1 1 0 0.25 0 0 0 1\n"
      "EDGE_SE3_PLANAR 0 1 100 1.5 -2 200 0.25 300\n";
  PoseGraph graph(&registry);
  ASSERT_TRUE(testing::ReadsInto(text, &graph));
  ASSERT_EQ(graph.factors().size(), 1u);
  const Factor& factor = graph.factors()[0];
  EXPECT_TRUE(factor.measurement.empty());
  EXPECT_EQ(factor.information(0, 1), 1.5);
  EXPECT_EQ(factor.information(2, 1), 0.25);
  EXPECT_EQ(factor.information(2, 2), 300.0);

  std::ostringstream written;
  WriteG2oToStream(graph, written);
  PoseGraph again(&registry);
  ASSERT_TRUE(testing::ReadsInto(written.str(), &again)) << written.str();
  ASSERT_EQ(again.factors().size(), 1u);
  EXPECT_EQ(again.factors()[0].tag, kPlanarMotionTag);
  EXPECT_EQ(again.factors()[0].vertices, factor.vertices);
  EXPECT_EQ(again.factors()[0].information, factor.information);
  // A new factor (no source text) is written in the default layout and read back the same.
  Factor copy = factor;
  copy.source_text.clear();
  PoseGraph built(&registry);
  for (const Vertex& vertex : graph.vertices())
    ASSERT_TRUE(built.AddVertex(vertex.id, vertex.tag, vertex.estimate.data()).ok());
  ASSERT_TRUE(built.AddFactor(copy).ok());
  std::ostringstream rewritten;
  WriteG2oToStream(built, rewritten);
  EXPECT_THAT(rewritten.str(), HasSubstr("EDGE_SE3_PLANAR 0 1 100 1.5 -2 200 0.25 300\n"));
}

// How far planar_loop.g2o's poses are off the floor z = 0 of vertex 0 (the gauge).
struct OffFloor {
  double height = 0.0;  // max |z|, metres
  double tilt = 0.0;    // max angle of a pose's up axis from +z, radians
};

OffFloor Measure(const PoseGraph& graph) {
  OffFloor off;
  for (const Vertex& vertex : graph.vertices()) {
    const SE3 pose = SE3::FromArray(vertex.estimate.data());
    off.height = std::max(off.height, std::abs(pose.t.z()));
    const double up_z = std::clamp((pose.q * Eigen::Vector3d::UnitZ()).z(), -1.0, 1.0);
    off.tilt = std::max(off.tilt, std::acos(up_z));
  }
  return off;
}

// Reads planar_loop.g2o into `graph` (with its registry) and optimizes it.
void OptimizePlanarLoop(const ReadOptions& read_options, PoseGraph* graph,
                        OptimizerSummary* summary, OffFloor* before) {
  const Status read =
      ReadGraph(CAIRN_PLANAR_LOOP_FILE, GraphFormat::kAuto, read_options, graph, nullptr);
  ASSERT_TRUE(read.ok()) << read.ToString();
  *before = Measure(*graph);
  const Status optimized = Optimize(graph, OptimizerOptions(), summary);
  ASSERT_TRUE(optimized.ok()) << optimized.ToString();
}

// The built-in factors and the example's factor registered in code, for the whole test program.
const FactorRegistry& InCodeRegistry() {
  static const FactorRegistry* registry = [] {
    auto* r = new FactorRegistry;
    EXPECT_TRUE(RegisterBuiltinFactors(r).ok());
    EXPECT_TRUE(cairn_examples::RegisterPlanarMotionFactor(r).ok());
    return r;
  }();
  return *registry;
}

TEST(PlanarMotionTest, BringsTheExampleLoopBackToTheFloor) {
  PoseGraph graph(&InCodeRegistry());
  OptimizerSummary summary;
  OffFloor before;
  ASSERT_NO_FATAL_FAILURE(OptimizePlanarLoop(ReadOptions(), &graph, &summary, &before));
  EXPECT_EQ(summary.vertices, 17);
  EXPECT_EQ(summary.factors, 32);
  EXPECT_TRUE(summary.converged) << summary.termination;
  // The file's odometry climbs to 0.32 m and tilts 0.1 rad; the factor's 1 cm / 0.01 rad
  // sigmas outweigh the odometry's 0.02 rad pitch bias by ~100x, so a few mm remain.
  EXPECT_GT(before.height, 0.3);
  EXPECT_GT(before.tilt, 0.09);
  const OffFloor after = Measure(graph);
  EXPECT_LT(after.height, 0.01);
  EXPECT_LT(after.tilt, 0.005);
  EXPECT_LT(summary.final_chi2, 0.02 * summary.initial_chi2);
}

TEST(PlanarMotionTest, WithoutTheFactorTheLoopStaysOffTheFloor) {
  ReadOptions skip;
  skip.skip_unknown_tags = true;
  PoseGraph graph(&testing::BuiltinRegistry());
  OptimizerSummary summary;
  OffFloor before;
  ASSERT_NO_FATAL_FAILURE(OptimizePlanarLoop(skip, &graph, &summary, &before));
  EXPECT_EQ(summary.factors, 16);
  // The odometry alone is consistent with the climbing guess: nothing to pull it down.
  EXPECT_NEAR(Measure(graph).height, before.height, 1e-6);
}

#ifdef CAIRN_PLANAR_MOTION_PLUGIN

TEST(PlanarMotionPluginTest, OptimizesTheExampleLoopLikeTheInCodeRegistration) {
  PoseGraph expected(&InCodeRegistry());
  OptimizerSummary expected_summary;
  OffFloor before;
  ASSERT_NO_FATAL_FAILURE(OptimizePlanarLoop(ReadOptions(), &expected, &expected_summary, &before));

  FactorRegistry registry;
  ASSERT_TRUE(RegisterBuiltinFactors(&registry).ok());
  std::vector<std::string> tags;
  const Status loaded = LoadFactorPlugin(CAIRN_PLANAR_MOTION_PLUGIN, &registry, &tags);
  ASSERT_TRUE(loaded.ok()) << loaded.ToString();
  EXPECT_EQ(tags, std::vector<std::string>{kPlanarMotionTag});
  const FactorType* type = registry.Find(kPlanarMotionTag);
  ASSERT_NE(type, nullptr);
  EXPECT_EQ(type->name, "planar_motion_se3");
  PoseGraph graph(&registry);
  OptimizerSummary summary;
  ASSERT_NO_FATAL_FAILURE(OptimizePlanarLoop(ReadOptions(), &graph, &summary, &before));
  const OffFloor after = Measure(graph);
  EXPECT_LT(after.height, 0.01);
  EXPECT_LT(after.tilt, 0.005);
  // The same code, compiled into the plugin: the same optimum.
  EXPECT_NEAR(summary.final_chi2, expected_summary.final_chi2, 1e-9 * expected_summary.final_chi2);
  EXPECT_NEAR(after.height, Measure(expected).height, 1e-9);
}

TEST(PlanarMotionPluginTest, ClashesWithTheInCodeRegistration) {
  FactorRegistry registry;
  ASSERT_TRUE(cairn_examples::RegisterPlanarMotionFactor(&registry).ok());
  const Status status = LoadFactorPlugin(CAIRN_PLANAR_MOTION_PLUGIN, &registry);
  EXPECT_EQ(status.message(), std::string(CAIRN_PLANAR_MOTION_PLUGIN) +
                                  ": factor tag 'EDGE_SE3_PLANAR' is already registered (by "
                                  "'planar_motion_se3')");
  EXPECT_EQ(registry.Tags().size(), 1u);
}

#endif  // CAIRN_PLANAR_MOTION_PLUGIN

}  // namespace
}  // namespace cairn
