// The one-line builders (graph_builders.h): each makes the factor its file line makes, and bad
// input is the graph's own Status.
#include "cairn/factors/graph_builders.h"

#include <string>

#include "builtin_test_util.h"
#include "cairn/core/graph_io.h"
#include "cairn/core/text_fields.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"

namespace cairn {
namespace {

using ::testing::HasSubstr;

// The factors of two graphs are the same: tags, vertices, measurements and information exactly.
void ExpectSameFactors(const PoseGraph& built, const PoseGraph& read) {
  ASSERT_EQ(built.vertices().size(), read.vertices().size());
  for (size_t i = 0; i < built.vertices().size(); ++i) {
    EXPECT_EQ(built.vertices()[i].id, read.vertices()[i].id);
    EXPECT_EQ(built.vertices()[i].tag, read.vertices()[i].tag);
    EXPECT_EQ(built.vertices()[i].estimate, read.vertices()[i].estimate);
    EXPECT_EQ(built.vertices()[i].fixed, read.vertices()[i].fixed);
  }
  ASSERT_EQ(built.factors().size(), read.factors().size());
  for (size_t i = 0; i < built.factors().size(); ++i) {
    const Factor& a = built.factors()[i];
    const Factor& b = read.factors()[i];
    EXPECT_EQ(a.tag, b.tag);
    EXPECT_EQ(a.vertices, b.vertices);
    EXPECT_EQ(a.measurement, b.measurement) << a.tag;
    EXPECT_EQ(a.information, b.information) << a.tag;
  }
}

TEST(GraphBuildersTest, PlanarBuildersMakeTheFileLinesFactors) {
  PoseGraph built(&testing::BuiltinRegistry());
  ASSERT_TRUE(AddPose(&built, 0, SE2(0, 0, 0), /*fixed=*/true).ok());
  ASSERT_TRUE(AddPose(&built, 1, SE2(1, 0.5, 0.25)).ok());
  Eigen::Matrix3d information;
  information << 4, 1, 0, 1, 5, 0.5, 0, 0.5, 6;
  ASSERT_TRUE(AddRelativePose(&built, 0, 1, SE2(1, 0.5, 0.25), information).ok());
  ASSERT_TRUE(AddPosePrior(&built, 1, SE2(1, 0.5, 0.25), information).ok());
  ASSERT_TRUE(
      AddPositionPrior(&built, 1, Eigen::Vector2d(1, 0.5), Eigen::Matrix2d::Identity() * 2).ok());

  const PoseGraph read = testing::GraphFromText(
      "VERTEX_SE2 0 0 0 0\n"
      "VERTEX_SE2 1 1 0.5 0.25\n"
      "FIX 0\n"
      "EDGE_SE2 0 1 1 0.5 0.25 4 1 0 5 0.5 6\n"
      "EDGE_PRIOR_SE2 1 1 0.5 0.25 4 1 0 5 0.5 6\n"
      "EDGE_PRIOR_SE2_XY 1 1 0.5 2 0 2\n");
  ExpectSameFactors(built, read);
}

TEST(GraphBuildersTest, SpatialBuildersMakeTheFileLinesFactors) {
  const SE3 pose(Eigen::Vector3d(1, 2, 3),
                 Eigen::Quaterniond(Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitZ())));
  PoseGraph built(&testing::BuiltinRegistry());
  ASSERT_TRUE(AddPose(&built, 0, SE3()).ok());
  ASSERT_TRUE(AddPose(&built, 1, pose).ok());
  const Eigen::Matrix<double, 6, 6> information = Eigen::Matrix<double, 6, 6>::Identity() * 3;
  ASSERT_TRUE(AddRelativePose(&built, 0, 1, pose, information).ok());
  ASSERT_TRUE(AddPosePrior(&built, 0, SE3(), information).ok());
  ASSERT_TRUE(
      AddPositionPrior(&built, 1, Eigen::Vector3d(1, 2, 3), Eigen::Matrix3d::Identity()).ok());

  double values[7];
  pose.ToArray(values);
  std::string q;
  for (int i = 3; i < 7; ++i) q += " " + FormatDouble(values[i]);
  const std::string info6 = " 3 0 0 0 0 0 3 0 0 0 0 3 0 0 0 3 0 0 3 0 3";
  PoseGraph read(&testing::BuiltinRegistry());
  ASSERT_TRUE(
      testing::ReadsInto("VERTEX_SE3:QUAT 0 0 0 0 0 0 0 1\n"
                         "VERTEX_SE3:QUAT 1 1 2 3" +
                             q +
                             "\n"
                             "EDGE_SE3:QUAT 0 1 1 2 3" +
                             q + info6 +
                             "\n"
                             "EDGE_SE3_PRIOR 0 0 0 0 0 0 0 0 1" +
                             info6 +
                             "\n"
                             "EDGE_SE3_XYZ_PRIOR 1 0 1 2 3 1 0 0 1 0 1\n",
                         &read));
  ExpectSameFactors(built, read);
}

TEST(GraphBuildersTest, BadInputIsTheGraphsStatusAndAddsNothing) {
  PoseGraph graph(&testing::BuiltinRegistry());
  ASSERT_TRUE(AddPose(&graph, 0, SE2()).ok());
  Status status = AddRelativePose(&graph, 0, 7, SE2(1, 0, 0), Eigen::Matrix3d::Identity());
  EXPECT_THAT(status.message(), HasSubstr("EDGE_SE2 refers to missing vertex 7"));
  status = AddPosePrior(&graph, 0, SE2(), -Eigen::Matrix3d::Identity());
  EXPECT_THAT(status.message(), HasSubstr("not positive definite"));
  status = AddPositionPrior(&graph, 0, Eigen::Vector3d(0, 0, 0), Eigen::Matrix3d::Identity());
  EXPECT_THAT(status.message(), HasSubstr("needs an SE3 vertex"));
  EXPECT_FALSE(AddPose(&graph, 0, SE2(1, 1, 1)).ok()) << "duplicate id";
  EXPECT_TRUE(graph.factors().empty());
  EXPECT_EQ(graph.vertices().size(), 1u);
}

}  // namespace
}  // namespace cairn
