// Point landmarks: g2o's VERTEX_XY / EDGE_SE2_XY and VERTEX_TRACKXYZ / EDGE_SE3_TRACKXYZ.
// Residuals against an independent computation (Eigen isometries) and Jacobians against numeric
// differentiation (ceres::GradientChecker, through the pose manifolds); the committed graphs
// tests/graphs/landmarks_se{2,3}.g2o (tests/landmark_test_util.h) read with chi2 equal to the
// independent evaluation and written back verbatim; bad lines; landmarks placed by the spanning
// tree from their first observation, rooted at a pose. Optimizing them (and the gauge held on a
// pose, not on a landmark): tests/solvers/builtin_factors_optimize_test.cc.
#include <cmath>
#include <fstream>
#include <memory>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "builtin_test_util.h"
#include "cairn/core/graph_io.h"
#include "cairn/core/manifolds.h"
#include "cairn/core/spanning_tree.h"
#include "cairn/factors/point_observation.h"
#include "cairn/factors/point_variables.h"
#include "cost_test_util.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "landmark_test_util.h"

namespace cairn {
namespace {

using testing::BuiltinRegistry;
using ::testing::ElementsAre;
using ::testing::HasSubstr;
using testing::Uniform;

// The observation cost of a `kind` pose at random poses, points and measurements: residuals
// equal g2o's error (Eigen isometries) weighted by the upper Cholesky factor of the information,
// Jacobians match numeric differences through the pose's manifold.
void CheckObservationsAtRandomStates(VertexKind kind, uint32_t seed) {
  std::mt19937 rng(seed);
  const bool planar = kind == VertexKind::kSE2;
  const int d = planar ? 2 : 3;  // the point's dimension
  const SE2Manifold se2;
  const SE3Manifold se3;
  const std::vector<const ceres::Manifold*> manifolds = {
      planar ? static_cast<const ceres::Manifold*>(&se2) : &se3, nullptr};
  for (int trial = 0; trial < 100; ++trial) {
    SCOPED_TRACE("trial " + std::to_string(trial));
    std::vector<double> pose;
    if (planar) {
      pose = {Uniform(&rng, -20, 20), Uniform(&rng, -20, 20), Uniform(&rng, -M_PI, M_PI)};
    } else {
      const Eigen::Quaterniond q = testing::RandomQuaternion(&rng);
      pose = {Uniform(&rng, -20, 20),
              Uniform(&rng, -20, 20),
              Uniform(&rng, -20, 20),
              q.x(),
              q.y(),
              q.z(),
              q.w()};
    }
    std::vector<double> point(d), z(d);
    for (double& value : point) value = Uniform(&rng, -20, 20);
    for (double& value : z) value = Uniform(&rng, -5, 5);
    const Eigen::MatrixXd information = testing::RandomInformation(d, &rng, 4.0);
    const std::unique_ptr<ceres::CostFunction> cost =
        planar ? MakePointObservationSE2Cost(Eigen::Vector2d(z[0], z[1]), information)
               : MakePointObservationSE3Cost(Eigen::Vector3d(z[0], z[1], z[2]), information);
    ASSERT_EQ(cost->num_residuals(), d);
    ASSERT_EQ(cost->parameter_block_sizes(),
              (std::vector<int32_t>{static_cast<int32_t>(pose.size()), d}));
    const Eigen::VectorXd e =
        planar ? Eigen::VectorXd(testing::G2oErrorSE2XY(pose.data(), point.data(), z.data()))
               : Eigen::VectorXd(testing::G2oErrorSE3XYZ(pose.data(), point.data(), z.data()));
    testing::ExpectWeightedError(testing::Residual(*cost, {pose.data(), point.data()}), e,
                                 information);
    testing::ExpectJacobiansMatchNumeric(*cost, manifolds, {pose.data(), point.data()});
  }
}

TEST(PointObservationTest, SE2ResidualsAndJacobiansAtRandomStates) {
  CheckObservationsAtRandomStates(VertexKind::kSE2, 77);
}

TEST(PointObservationTest, SE3ResidualsAndJacobiansAtRandomStates) {
  CheckObservationsAtRandomStates(VertexKind::kSE3, 78);
}

TEST(PointObservationTest, TypesAreG2osShapes) {
  const FactorType* se2 = BuiltinRegistry().Find(kPointObservationSE2Tag);
  ASSERT_NE(se2, nullptr);
  EXPECT_THAT(se2->vertex_types, ElementsAre("VERTEX_SE2", "VERTEX_XY"));
  EXPECT_EQ(se2->measurement_size, 2);
  EXPECT_EQ(se2->error_size, 2);
  EXPECT_FALSE(se2->is_absolute || se2->relative_pose || se2->carries_se3_offset);
  EXPECT_TRUE(se2->predict_forward && !se2->predict_backward);
  const FactorType* se3 = BuiltinRegistry().Find(kPointObservationSE3Tag);
  ASSERT_NE(se3, nullptr);
  EXPECT_THAT(se3->vertex_types, ElementsAre("VERTEX_SE3:QUAT", "VERTEX_TRACKXYZ"));
  EXPECT_EQ(se3->measurement_size, 3);
  EXPECT_EQ(se3->error_size, 3);
  EXPECT_TRUE(se3->carries_se3_offset);
  EXPECT_TRUE(se3->predict_forward && !se3->predict_backward);
  // The predictions place the point where the measurement says, in the world frame.
  Factor factor;
  factor.measurement = {1.0, 2.0};
  const double pose2[3] = {3.0, 4.0, M_PI / 2};
  double point2[2];
  se2->predict_forward(factor, pose2, point2);
  EXPECT_NEAR(point2[0], 1.0, 1e-12);
  EXPECT_NEAR(point2[1], 5.0, 1e-12);
  factor.measurement = {1.0, 2.0, 3.0};
  const Eigen::Quaterniond q(Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitZ()));
  const double pose3[7] = {3.0, 4.0, 5.0, q.x(), q.y(), q.z(), q.w()};
  double point3[3];
  se3->predict_forward(factor, pose3, point3);
  EXPECT_NEAR(point3[0], 1.0, 1e-12);
  EXPECT_NEAR(point3[1], 5.0, 1e-12);
  EXPECT_NEAR(point3[2], 8.0, 1e-12);
}

using testing::LandmarkFile;
using testing::ReadFileText;

class LandmarkGraphTest : public ::testing::TestWithParam<LandmarkFile> {};

TEST_P(LandmarkGraphTest, ReadsWithChi2EqualToTheIndependentOne) {
  const LandmarkFile& file = GetParam();
  PoseGraph graph(&BuiltinRegistry());
  ASSERT_TRUE(testing::ReadLandmarkFile(file, &graph));
  const double chi2 = testing::CostChi2(graph);
  const double independent = testing::IndependentChi2(graph);
  EXPECT_NEAR(chi2, independent, 1e-9 * independent);
  EXPECT_GT(chi2, 100.0);  // the landmarks start 0.2-0.4 m off
}

TEST_P(LandmarkGraphTest, UnchangedGraphWritesTheFilesDataLinesVerbatim) {
  const LandmarkFile& file = GetParam();
  const std::string path = testing::TestGraphPath(file.name);
  PoseGraph graph(&BuiltinRegistry());
  ASSERT_TRUE(ReadGraph(path, GraphFormat::kAuto, ReadOptions(), &graph, nullptr).ok());
  std::ostringstream written;
  WriteG2oToStream(graph, written);
  // Every vertex and factor line of the file comes back as it was.
  std::istringstream lines(ReadFileText(path));
  std::string line;
  int data_lines = 0;
  while (std::getline(lines, line)) {
    if (line.rfind("VERTEX_", 0) != 0 && line.rfind("EDGE_", 0) != 0) continue;
    ++data_lines;
    EXPECT_THAT(written.str(), HasSubstr(line + "\n"));
  }
  EXPECT_EQ(data_lines, file.poses + file.points + file.odometry + file.observations);
}

INSTANTIATE_TEST_SUITE_P(Files, LandmarkGraphTest, ::testing::ValuesIn(testing::LandmarkFiles()),
                         testing::LandmarkFileName);

struct BadLine {
  std::string name;
  std::string text;
  std::string where;  // "bad.g2o:line: TAG"
  std::string why;
};

std::vector<BadLine> BadLines() {
  const std::string se2 = "VERTEX_SE2 0 0 0 0\nVERTEX_XY 1 1 2\n";
  const std::string se3 = "VERTEX_SE3:QUAT 0 0 0 0 0 0 0 1\nVERTEX_TRACKXYZ 1 1 2 3\n";
  return {
      {"PointTooFewFields", "VERTEX_XY 1 2\n", "bad.g2o:1: VERTEX_XY",
       "expected 3 fields after the tag (id and 2 values), got 2"},
      {"PointTooManyFields", "VERTEX_TRACKXYZ 1 2 3 4 5\n", "bad.g2o:1: VERTEX_TRACKXYZ",
       "expected 4 fields after the tag (id and 3 values), got 5"},
      {"PointNaN", "VERTEX_XY 1 nan 2\n", "bad.g2o:1: VERTEX_XY", "nan"},
      {"PointInf", "VERTEX_TRACKXYZ 1 1 inf 2\n", "bad.g2o:1: VERTEX_TRACKXYZ", "inf"},
      {"ObservationTooFewFields", se2 + "EDGE_SE2_XY 0 1 1 2 1 0\n", "bad.g2o:3: EDGE_SE2_XY",
       "expected 7 fields after the tag (2 ids, 2 measurement values, 3 information entries), got "
       "6"},
      {"ObservationNaN", se2 + "EDGE_SE2_XY 0 1 1 nan 1 0 1\n", "bad.g2o:3: EDGE_SE2_XY", "nan"},
      {"ObservationUnknownVertex", se2 + "EDGE_SE2_XY 0 7 1 2 1 0 1\n", "bad.g2o:3",
       "EDGE_SE2_XY refers to missing vertex 7"},
      {"ObservationOfAPose", se2 + "VERTEX_SE2 2 1 0 0\nEDGE_SE2_XY 0 2 1 2 1 0 1\n", "bad.g2o:4",
       "EDGE_SE2_XY needs an XY vertex, but vertex 2 is SE2"},
      {"ObservationFromAPoint", se2 + "EDGE_SE2_XY 1 0 1 2 1 0 1\n", "bad.g2o:3",
       "EDGE_SE2_XY needs an SE2 vertex, but vertex 1 is XY"},
      {"ObservationOfA3DPoint", se2 + "VERTEX_TRACKXYZ 2 1 2 3\nEDGE_SE2_XY 0 2 1 2 1 0 1\n",
       "bad.g2o:4", "needs an XY vertex, but vertex 2 is XYZ"},
      {"ObservationIndefiniteInformation", se2 + "EDGE_SE2_XY 0 1 1 2 1 2 1\n", "bad.g2o:3",
       "not positive definite"},
      {"TrackTooFewFields", se3 + "EDGE_SE3_TRACKXYZ 0 1 1 2 3 1 0 0 1 0 1\n",
       "bad.g2o:3: EDGE_SE3_TRACKXYZ",
       "(2 ids, 1 offset id, 3 measurement values, 6 information entries), got 11"},
      {"TrackNonZeroOffset", se3 + "EDGE_SE3_TRACKXYZ 0 1 2 1 2 3 1 0 0 1 0 1\n",
       "bad.g2o:3: EDGE_SE3_TRACKXYZ", "offset id 2 is not supported"},
      {"TrackNaN", se3 + "EDGE_SE3_TRACKXYZ 0 1 0 1 nan 3 1 0 0 1 0 1\n",
       "bad.g2o:3: EDGE_SE3_TRACKXYZ", "nan"},
      {"TrackUnknownVertex", se3 + "EDGE_SE3_TRACKXYZ 0 9 0 1 2 3 1 0 0 1 0 1\n", "bad.g2o:3",
       "missing vertex 9"},
      {"TrackOfA2DPoint", se3 + "VERTEX_XY 2 1 2\nEDGE_SE3_TRACKXYZ 0 2 0 1 2 3 1 0 0 1 0 1\n",
       "bad.g2o:4", "needs an XYZ vertex, but vertex 2 is XY"},
      {"TrackFromAnSE2Pose",
       se3 + "VERTEX_SE2 2 0 0 0\nEDGE_SE3_TRACKXYZ 2 1 0 1 2 3 1 0 0 1 0 1\n", "bad.g2o:4",
       "needs an SE3 vertex, but vertex 2 is SE2"},
      {"DuplicateIdAcrossTypes", se2 + "VERTEX_XY 0 5 5\n", "bad.g2o:3: VERTEX_XY",
       "duplicate vertex id 0"},
  };
}

class LandmarkBadLineTest : public ::testing::TestWithParam<BadLine> {};

TEST_P(LandmarkBadLineTest, FailsNamingTheLineAndLeavesTheGraphEmpty) {
  const BadLine& bad = GetParam();
  testing::ExpectReadFails(BuiltinRegistry(), bad.text, bad.where, bad.why);
}

INSTANTIATE_TEST_SUITE_P(Lines, LandmarkBadLineTest, ::testing::ValuesIn(BadLines()),
                         [](const ::testing::TestParamInfo<BadLine>& info) {
                           return info.param.name;
                         });

// The file's factor lines alone: every vertex is made from the factors and placed by the
// spanning tree, each landmark from the first observation the tree reaches it by.
TEST(LandmarkSpanningTreeTest, EdgesOnlyFilePlacesLandmarksFromAnObservation) {
  PoseGraph graph(&BuiltinRegistry());
  EXPECT_TRUE(testing::ReadTextOrFail(testing::EdgeLinesOf("landmarks_se2.g2o"), &graph)
                  .vertices_from_factors);
  ASSERT_EQ(graph.vertices().size(), 17u);
  EXPECT_EQ(graph.FindVertex(100)->tag, kPointXYTag);
  const FactorType& observation = *BuiltinRegistry().Find(kPointObservationSE2Tag);
  for (VertexId id = 100; id <= 104; ++id) {
    const double* landmark = graph.FindVertex(id)->estimate.data();
    bool placed_by_an_observation = false;
    bool seen_from_the_root = false;
    double from_root[2] = {0, 0};
    for (const Factor& factor : graph.factors()) {
      if (factor.tag != kPointObservationSE2Tag || factor.vertices[1] != id) continue;
      double predicted[2];
      observation.predict_forward(factor, graph.FindVertex(factor.vertices[0])->estimate.data(),
                                  predicted);
      placed_by_an_observation |= predicted[0] == landmark[0] && predicted[1] == landmark[1];
      if (factor.vertices[0] == 0 && !seen_from_the_root) {
        seen_from_the_root = true;
        std::copy(predicted, predicted + 2, from_root);
      }
    }
    EXPECT_TRUE(placed_by_an_observation) << id;
    // Pose 0 is the root: what it sees is placed from its first observation of it.
    if (seen_from_the_root) {
      EXPECT_EQ(landmark[0], from_root[0]) << id;
      EXPECT_EQ(landmark[1], from_root[1]) << id;
    }
  }
}

TEST(LandmarkSpanningTreeTest, RootsAtThePoseNotAtALowerLandmarkId) {
  PoseGraph graph(&BuiltinRegistry());
  // Landmark 0 has the lowest id; a point predicts nothing, so the tree grows from pose 1.
  ASSERT_TRUE(testing::ReadsInto(testing::kLandmarkWithTheLowestId, &graph));
  ASSERT_TRUE(InitializeFromSpanningTree(&graph).ok());
  EXPECT_EQ(graph.FindVertex(1)->estimate[0], 0.0);
  EXPECT_NEAR(graph.FindVertex(2)->estimate[0], 1.0, 1e-12);
  EXPECT_NEAR(graph.FindVertex(2)->estimate[2], 0.5, 1e-12);
  // The point: pose 2 at (1, 0, 0.5) sees it at (1, 1) in its frame.
  const double c = std::cos(0.5), s = std::sin(0.5);
  EXPECT_NEAR(graph.FindVertex(0)->estimate[0], 1.0 + c - s, 1e-12);
  EXPECT_NEAR(graph.FindVertex(0)->estimate[1], s + c, 1e-12);
}

}  // namespace
}  // namespace cairn
