#include "cairn/analysis/edge_weights.h"

#include <cmath>
#include <random>

#include <Eigen/Eigenvalues>

#include "builtin_test_util.h"
#include "gtest/gtest.h"
#include "structure_test_util.h"

namespace cairn {
namespace {

TEST(IsotropicWeights, DiagonalInformationByEachRule) {
  Eigen::MatrixXd info = Eigen::Vector3d(4.0, 16.0, 9.0).asDiagonal();
  double wt = 0.0, wr = 0.0;
  ASSERT_TRUE(IsotropicWeights(info, 2, WeightRule::kGeometricMean, &wt, &wr).ok());
  EXPECT_NEAR(wt, 8.0, 1e-12);  // sqrt(4 * 16)
  EXPECT_NEAR(wr, 9.0, 1e-12);
  ASSERT_TRUE(IsotropicWeights(info, 2, WeightRule::kTraceMean, &wt, &wr).ok());
  EXPECT_NEAR(wt, 10.0, 1e-12);
  ASSERT_TRUE(IsotropicWeights(info, 2, WeightRule::kLowerBound, &wt, &wr).ok());
  EXPECT_NEAR(wt, 4.0, 1e-12);  // block-diagonal: c = 1
  EXPECT_NEAR(wr, 9.0, 1e-12);
  ASSERT_TRUE(IsotropicWeights(info, 2, WeightRule::kUpperBound, &wt, &wr).ok());
  EXPECT_NEAR(wt, 16.0, 1e-12);
  EXPECT_NEAR(wr, 9.0, 1e-12);
}

// The bound weights sandwich a full (coupled) information matrix: Omega - W_lower >= 0 and
// W_upper - Omega >= 0, and each is tight (a zero eigenvalue).
TEST(IsotropicWeights, BoundWeightsSandwichACoupledMatrix) {
  std::mt19937 rng(3);
  for (int trial = 0; trial < 20; ++trial) {
    const Eigen::MatrixXd info = testing::RandomInformation(6, &rng, 10.0);
    double lt = 0, lr = 0, ut = 0, ur = 0;
    ASSERT_TRUE(IsotropicWeights(info, 3, WeightRule::kLowerBound, &lt, &lr).ok());
    ASSERT_TRUE(IsotropicWeights(info, 3, WeightRule::kUpperBound, &ut, &ur).ok());
    Eigen::VectorXd lower(6), upper(6);
    lower << lt, lt, lt, lr, lr, lr;
    upper << ut, ut, ut, ur, ur, ur;
    const Eigen::MatrixXd below = info - Eigen::MatrixXd(lower.asDiagonal());
    const Eigen::MatrixXd above = Eigen::MatrixXd(upper.asDiagonal()) - info;
    const double scale = info.norm();
    EXPECT_NEAR(Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(below).eigenvalues()(0), 0.0,
                1e-9 * scale);
    EXPECT_NEAR(Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(above).eigenvalues()(0), 0.0,
                1e-9 * scale);
  }
}

TEST(IsotropicWeights, RejectsBadInformation) {
  double wt = 0, wr = 0;
  Eigen::MatrixXd zero = Eigen::MatrixXd::Zero(3, 3);
  EXPECT_FALSE(IsotropicWeights(zero, 2, WeightRule::kGeometricMean, &wt, &wr).ok());
  Eigen::MatrixXd nan = Eigen::MatrixXd::Identity(3, 3);
  nan(0, 0) = std::nan("");
  EXPECT_FALSE(IsotropicWeights(nan, 2, WeightRule::kTraceMean, &wt, &wr).ok());
  EXPECT_FALSE(
      IsotropicWeights(Eigen::MatrixXd::Identity(3, 3), 3, WeightRule::kTraceMean, &wt, &wr).ok());
}

TEST(BuildGraphStructure, ReadsEdgesPriorsAndGauge) {
  PoseGraph graph = testing::GraphFromText(
      "VERTEX_SE2 5 0 0 0\nVERTEX_SE2 3 1 0 0\nVERTEX_SE2 7 2 0 0\n"
      "EDGE_SE2 5 3 1 0 0 4 0 0 16 0 9\n"
      "EDGE_SE2 3 7 1 0 0 1 0 0 1 0 1\n");
  GraphStructure s;
  ASSERT_TRUE(BuildGraphStructure(graph, WeightRule::kGeometricMean, &s).ok());
  ASSERT_EQ(s.vertex_count(), 3);
  ASSERT_EQ(s.edges.size(), 2u);
  EXPECT_NEAR(s.edges[0].translation, 8.0, 1e-12);
  EXPECT_NEAR(s.edges[0].rotation, 9.0, 1e-12);
  // Gauge: the lowest id (3, analysis index 1), not the first vertex.
  EXPECT_EQ(s.translation_removed, (std::vector<bool>{false, true, false}));
  EXPECT_EQ(s.rotation_removed, (std::vector<bool>{false, true, false}));

  // A full prior: nothing removed, the prior is a ground weight.
  PoseGraph with_prior = graph;
  Factor prior;
  prior.tag = "EDGE_PRIOR_SE2";
  prior.vertices = {7};
  prior.measurement = {2, 0, 0};
  prior.information = Eigen::Vector3d(2.0, 2.0, 5.0).asDiagonal();
  ASSERT_TRUE(with_prior.AddFactor(prior).ok());
  ASSERT_TRUE(BuildGraphStructure(with_prior, WeightRule::kGeometricMean, &s).ok());
  EXPECT_EQ(s.translation_removed, (std::vector<bool>(3, false)));
  EXPECT_NEAR(s.ground_translation[2], 2.0, 1e-12);
  EXPECT_NEAR(s.ground_rotation[2], 5.0, 1e-12);
}

TEST(BuildGraphStructure, DisconnectedGraphIsAClearError) {
  PoseGraph graph = testing::GraphFromText(
      "VERTEX_SE2 0 0 0 0\nVERTEX_SE2 1 1 0 0\nVERTEX_SE2 2 2 0 0\nVERTEX_SE2 3 3 0 0\n"
      "EDGE_SE2 0 1 1 0 0 1 0 0 1 0 1\nEDGE_SE2 2 3 1 0 0 1 0 0 1 0 1\n");
  GraphStructure s;
  const Status status = BuildGraphStructure(graph, WeightRule::kGeometricMean, &s);
  testing::ExpectError(status, Status::Code::kFailedPrecondition, "disconnected: 2 components");
}

TEST(BuildGraphStructure, GraphsWithoutEdgesAreAClearError) {
  PoseGraph empty(&testing::BuiltinRegistry());
  GraphStructure s;
  Status status = BuildGraphStructure(empty, WeightRule::kGeometricMean, &s);
  testing::ExpectError(status, Status::Code::kInvalidArgument, "no relative-pose factor");
  PoseGraph priors_only = testing::GraphFromText(
      "VERTEX_SE2 0 0 0 0\nVERTEX_SE2 1 1 0 0\n"
      "EDGE_PRIOR_SE2 0 0 0 0 1 0 0 1 0 1\nEDGE_PRIOR_SE2 1 1 0 0 1 0 0 1 0 1\n");
  status = BuildGraphStructure(priors_only, WeightRule::kGeometricMean, &s);
  testing::ExpectError(status, Status::Code::kInvalidArgument, "no relative-pose factor");
  PoseGraph mixed = testing::GraphFromText(
      "VERTEX_SE2 0 0 0 0\nVERTEX_SE2 1 1 0 0\nEDGE_SE2 0 1 1 0 0 1 0 0 1 0 1\n"
      "VERTEX_SE3:QUAT 2 0 0 0 0 0 0 1\nVERTEX_SE3:QUAT 3 1 0 0 0 0 0 1\n"
      "EDGE_SE3:QUAT 2 3 1 0 0 0 0 0 1 1 0 0 0 0 0 1 0 0 0 0 1 0 0 0 1 0 0 1 0 1\n");
  status = BuildGraphStructure(mixed, WeightRule::kGeometricMean, &s);
  EXPECT_NE(status.message().find("one vertex kind"), std::string::npos) << status.message();
}

// The Laplacian model is one of poses: a landmark graph is refused naming the first landmark
// (its observations are no pose edges, and leaving them out would misstate the connectivity).
TEST(BuildGraphStructure, LandmarkGraphIsAClearError) {
  const PoseGraph graph = testing::GraphFromText(
      "VERTEX_SE2 0 0 0 0\nVERTEX_SE2 1 1 0 0\nVERTEX_XY 7 1 1\n"
      "EDGE_SE2 0 1 1 0 0 1 0 0 1 0 1\nEDGE_SE2_XY 0 7 1 1 1 0 1\n");
  GraphStructure s;
  const Status status = BuildGraphStructure(graph, WeightRule::kGeometricMean, &s);
  testing::ExpectError(
      status, Status::Code::kFailedPrecondition,
      "graph-structure analysis needs pose vertices (VERTEX_SE2, VERTEX_SE3:QUAT), "
      "vertex 7 is VERTEX_XY");
}

// Position priors on enough vertices anchor the graph for Optimize (nothing held), but the
// Laplacian model's rotation part has no reference then; fewer remove the gauge's rotation only.
TEST(BuildGraphStructure, PositionPriorGauge) {
  const std::string graph_text =
      "VERTEX_SE2 0 0 0 0\nVERTEX_SE2 1 1 0 0\nEDGE_SE2 0 1 1 0 0 1 0 0 1 0 1\nEDGE_PRIOR_SE2_XY 1 "
      "1 0 1 0 1\n";
  const PoseGraph one = testing::GraphFromText(graph_text);
  GraphStructure s;
  ASSERT_TRUE(BuildGraphStructure(one, WeightRule::kGeometricMean, &s).ok());
  EXPECT_EQ(s.translation_removed, (std::vector<bool>{false, false}));
  EXPECT_EQ(s.rotation_removed, (std::vector<bool>{true, false}));
  EXPECT_DOUBLE_EQ(s.ground_translation[1], 1.0);
  const PoseGraph two = testing::GraphFromText(graph_text + "EDGE_PRIOR_SE2_XY 0 0 0 1 0 1\n");
  const Status status = BuildGraphStructure(two, WeightRule::kGeometricMean, &s);
  testing::ExpectError(status, Status::Code::kFailedPrecondition, "position priors on 2 vertices");
}

TEST(ValidateGraphStructure, RejectsZeroAndNanWeights) {
  GraphStructure s = testing::MakeStructure(3, {{0, 1}, {1, 2}});
  EXPECT_TRUE(ValidateGraphStructure(s).ok());
  s.edges[1].translation = 0.0;
  Status status = ValidateGraphStructure(s);
  EXPECT_FALSE(status.ok());
  EXPECT_NE(status.message().find("edge 1: weights must be finite and positive"),
            std::string::npos);
  s.edges[1].translation = -2.0;
  EXPECT_FALSE(ValidateGraphStructure(s).ok());
  s.edges[1].translation = 1.0;
  s.edges[0].rotation = std::nan("");
  EXPECT_FALSE(ValidateGraphStructure(s).ok());
  s.edges[0].rotation = 1.0;
  s.ground_translation[2] = -1.0;
  EXPECT_FALSE(ValidateGraphStructure(s).ok());
  s.ground_translation[2] = 0.0;
  s.translation_removed[0] = false;  // no gauge for translation
  status = ValidateGraphStructure(s);
  EXPECT_NE(status.message().find("no gauge for its translation"), std::string::npos)
      << status.message();
}

}  // namespace
}  // namespace cairn
