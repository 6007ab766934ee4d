// What only makes sense for poses refuses a landmark graph with a Status naming the first
// vertex that is not a pose (chordal initialization, the cycle-space solver, covariances asked
// of a landmark), while what is defined on landmarks works on them: covariances of the poses
// (the landmarks still shape them) and the alignment onto absolute priors (points move with
// their poses).
#include <string>
#include <vector>

#include "builtin_test_util.h"
#include "cairn/core/graph_io.h"
#include "cairn/factors/pose_prior.h"
#include "cairn/solvers/chordal_initialization.h"
#include "cairn/solvers/covariance.h"
#include "cairn/solvers/cycle_space_solver.h"
#include "cairn/solvers/optimizer.h"
#include "cairn/solvers/prior_alignment.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"

namespace cairn {
namespace {

using testing::BuiltinRegistry;
using ::testing::HasSubstr;

// tests/graphs/landmarks_se2.g2o: poses 0-11, then landmarks 100-104.
PoseGraph ReadLandmarks() {
  PoseGraph graph(&BuiltinRegistry());
  const Status status = ReadGraph(testing::TestGraphPath("landmarks_se2.g2o"), GraphFormat::kAuto,
                                  ReadOptions(), &graph, nullptr);
  EXPECT_TRUE(status.ok()) << status.ToString();
  return graph;
}

constexpr char kFirstLandmark[] =
    "needs pose vertices (VERTEX_SE2, VERTEX_SE3:QUAT), vertex 100 is VERTEX_XY";

TEST(PoseOnlyTest, ChordalInitializationRefusesLandmarks) {
  PoseGraph graph = ReadLandmarks();
  const PoseGraph before = graph;
  const Status status = InitializeChordal(&graph);
  EXPECT_EQ(status.code(), Status::Code::kFailedPrecondition);
  EXPECT_THAT(status.message(), HasSubstr(std::string("chordal initialization ") + kFirstLandmark));
  for (size_t i = 0; i < graph.vertices().size(); ++i) {
    EXPECT_EQ(graph.vertices()[i].estimate, before.vertices()[i].estimate);
  }
}

TEST(PoseOnlyTest, CycleSpaceSolverRefusesLandmarks) {
  PoseGraph graph = ReadLandmarks();
  CycleSolverSummary summary;
  const Status status = OptimizeCycleSpace(&graph, CycleSolverOptions(), &summary);
  EXPECT_EQ(status.code(), Status::Code::kFailedPrecondition);
  EXPECT_THAT(status.message(), HasSubstr(std::string("the cycle-space solver ") + kFirstLandmark));
}

TEST(PoseOnlyTest, CovariancesAreThePosesOnes) {
  PoseGraph graph = ReadLandmarks();
  OptimizerSummary summary;
  ASSERT_TRUE(Optimize(&graph, OptimizerOptions(), &summary).ok());
  std::vector<VertexCovariance> covariances;
  const Status all = ComputeMarginalCovariances(graph, {}, &covariances);
  ASSERT_TRUE(all.ok()) << all.ToString();
  ASSERT_EQ(covariances.size(), 12u);  // the poses; the landmarks have no pose kind
  EXPECT_TRUE(covariances[0].gauge);
  for (size_t i = 1; i < covariances.size(); ++i) {
    EXPECT_EQ(covariances[i].kind, VertexKind::kSE2);
    EXPECT_GT(covariances[i].covariance(0, 0), 0.0);
  }
  // Landmarks make the poses better known than odometry alone does.
  PoseGraph odometry(&BuiltinRegistry());
  for (const Vertex& vertex : graph.vertices()) {
    if (vertex.tag == kVertexSE2Tag) {
      ASSERT_TRUE(odometry.AddVertex(vertex).ok());
    }
  }
  for (const Factor& factor : graph.factors()) {
    if (factor.tag == "EDGE_SE2") {
      ASSERT_TRUE(odometry.AddFactor(factor).ok());
    }
  }
  std::vector<VertexCovariance> odometry_only;
  ASSERT_TRUE(ComputeMarginalCovariances(odometry, {6}, &odometry_only).ok());
  std::vector<VertexCovariance> with_landmarks;
  ASSERT_TRUE(ComputeMarginalCovariances(graph, {6}, &with_landmarks).ok());
  EXPECT_LT(with_landmarks[0].covariance.trace(), odometry_only[0].covariance.trace());

  const Status landmark = ComputeMarginalCovariances(graph, {6, 102}, &covariances);
  EXPECT_EQ(landmark.code(), Status::Code::kFailedPrecondition);
  EXPECT_THAT(landmark.message(),
              HasSubstr("covariance needs pose vertices (VERTEX_SE2, VERTEX_SE3:QUAT), vertex "
                        "102 is VERTEX_XY"));
  EXPECT_EQ(covariances.size(), 12u);  // untouched
}

TEST(PoseOnlyTest, AlignmentOntoPriorsMovesTheLandmarksWithThePoses) {
  PoseGraph graph = ReadLandmarks();
  double chi2_before = 0.0;
  ASSERT_TRUE(ComputeChi2(graph, &chi2_before).ok());
  Factor prior;
  prior.tag = kPosePriorSE2Tag;
  prior.vertices = {0};
  prior.measurement = {10.0, 5.0, 0.3};
  prior.information = Eigen::Matrix3d::Identity();
  ASSERT_TRUE(graph.AddFactor(prior).ok());
  PriorAlignmentReport report;
  ASSERT_TRUE(AlignToAbsolutePriors(&graph, &report).ok());
  EXPECT_EQ(report.pose, 1);
  EXPECT_NEAR(graph.FindVertex(0)->estimate[0], 10.0, 1e-12);
  EXPECT_NEAR(graph.FindVertex(0)->estimate[2], 0.3, 1e-12);
  // A rigid move: every relative and landmark factor keeps its error; the prior is met.
  PoseGraph without_prior(&BuiltinRegistry());
  for (const Vertex& vertex : graph.vertices()) ASSERT_TRUE(without_prior.AddVertex(vertex).ok());
  for (size_t f = 0; f + 1 < graph.factors().size(); ++f)
    ASSERT_TRUE(without_prior.AddFactor(graph.factors()[f]).ok());
  double chi2_after = 0.0;
  ASSERT_TRUE(ComputeChi2(without_prior, &chi2_after).ok());
  EXPECT_NEAR(chi2_after, chi2_before, 1e-9 * chi2_before);
}

}  // namespace
}  // namespace cairn
