// TORO / HOG-Man .graph reading over the core's test types (core_test_util.h): VERTEX2/EDGE2
// (information order) into the registry's pose types, bad input, and what a registry without
// them says. On the built-in poses (VERTEX3/EDGE3's roll-pitch-yaw and information mapping,
// chi2, the real datasets): tests/factors/pose_toro_io_test.cc.
#include <cmath>
#include <fstream>
#include <random>
#include <sstream>
#include <string>

#include <Eigen/LU>

#include "cairn/core/graph_io.h"
#include "cairn/core/information.h"
#include "cairn/core/pose_graph.h"
#include "core_test_util.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "test_util.h"

namespace cairn {
namespace {

using testing::CoreTestRegistry;
using ::testing::ElementsAre;
using ::testing::HasSubstr;

Status ReadToro(const std::string& text, PoseGraph* graph, ReadReport* report = nullptr) {
  return testing::ReadText(text, graph, report, ReadOptions(), GraphFormat::kToro, "inline.graph");
}

TEST(ToroReadTest, Vertex2AndEdge2WithInformationOrder) {
  PoseGraph graph(&CoreTestRegistry());
  ReadReport report;
  const Status status = ReadToro(
      "VERTEX2 0 0 0 0\n"
      "VERTEX2 1 1 0.1 0.2\n"
      "#LOOP\n"
      "\n"
      "EDGE2 0 1 1 0.1 0.05 10 1 20 30 2 3\n",
      &graph, &report);
  ASSERT_TRUE(status.ok()) << status.ToString();
  EXPECT_EQ(report.lines, 5);
  ASSERT_EQ(graph.vertices().size(), 2u);
  EXPECT_EQ(graph.vertices()[1].tag, kVertexSE2Tag);
  EXPECT_EQ(graph.vertices()[1].estimate[0], 1.0);
  EXPECT_EQ(graph.vertices()[1].estimate[1], 0.1);
  EXPECT_EQ(graph.vertices()[1].estimate[2], 0.2);
  ASSERT_EQ(graph.factors().size(), 1u);
  const Factor& factor = graph.factors()[0];
  EXPECT_EQ(factor.tag, "EDGE_TEST_SE2");  // the registry's relative pose of VERTEX_SE2
  EXPECT_THAT(factor.vertices, ElementsAre(0, 1));
  EXPECT_THAT(factor.measurement, ElementsAre(1.0, 0.1, 0.05));
  // inf_ff inf_fs inf_ss inf_rr inf_fr inf_sr -> [[ff fs fr], [fs ss sr], [fr sr rr]]
  Eigen::Matrix3d expected;
  expected << 10, 1, 2,  //
      1, 20, 3,          //
      2, 3, 30;
  EXPECT_EQ(factor.information, Eigen::MatrixXd(expected));
}

TEST(ToroReadTest, BadInputNamesFileLineAndTag) {
  struct Case {
    std::string text;
    std::string where;
    std::string why;
  };
  const std::string two = "VERTEX2 0 0 0 0\nVERTEX2 1 1 0 0\n";
  const std::string three = "VERTEX3 0 0 0 0 0 0 0\nVERTEX3 1 1 0 0 0 0 0\n";
  const std::string info21 = " 1 0 0 0 0 0 1 0 0 0 0 1 0 0 0 1 0 0 1 0 1";
  const Case cases[] = {
      {two + "EDGE2 0 1 1 0 0 1 0 1 1 0\n", "bad.graph:3: EDGE2", "expected 11"},
      {two + "EDGE2 0 1 1 0 0 1 0 1 1 0 0 0\n", "bad.graph:3: EDGE2", "expected 11"},
      {two + "VERTEX2 2 1 x 0\n", "bad.graph:3: VERTEX2", "not a number"},
      {"VERTEX3 0 0 0 0 0 nan 0\n", "bad.graph:1: VERTEX3", "non-finite"},
      {"VERTEX3 0 0 0 0 0 0\n", "bad.graph:1: VERTEX3", "expected 7"},
      {two + "VERTEX2 1 5 5 5\n", "bad.graph:3: VERTEX2", "duplicate"},
      {two + "EDGE2 0 1 1 0 0 1 0 1 -1 0 0\n", "bad.graph:3: EDGE2", "positive definite"},
      {two + "EDGE2 0 4 1 0 0 1 0 1 1 0 0\n", "bad.graph:3: EDGE2", "missing vertex 4"},
      {two + "EDGE2 1 1 1 0 0 1 0 1 1 0 0\n", "bad.graph:3: EDGE2", "self-loop"},
      {two + "EDGE3 0 1 1 0 0 0 0 0" + info21 + "\n", "bad.graph:3: EDGE3", "needs an SE3"},
      {three + "EDGE3 0 1 1 0 0 0 0 0 1 0 0\n", "bad.graph:3: EDGE3", "expected 29"},
      {three + "EDGE3 0 1 1 0 0 0 0 inf" + info21 + "\n", "bad.graph:3: EDGE3", "non-finite"},
      {two + "VERTEX_SE2 2 0 0 0\n", "bad.graph:3: VERTEX_SE2", "unknown tag"},
      {"", "bad.graph", "empty"},
      {"#LOOP\n#SEQUENTIAL\n", "bad.graph", "empty"},
  };
  for (const Case& c : cases) {
    testing::ExpectReadFails(CoreTestRegistry(), c.text, c.where, c.why, GraphFormat::kToro,
                             "bad.graph");
  }
}

// Core names no factor tag: TORO's lines become the registry's pose variable types and their
// relative-pose factor types, so without them the read fails at the first line needing one.
TEST(ToroReadTest, NeedsTheRegistrysPoseTypes) {
  const std::string text = "VERTEX2 0 0 0 0\nVERTEX2 1 1 0 0\nEDGE2 0 1 1 0 0 1 0 1 1 0 0\n";
  const FactorRegistry empty;
  PoseGraph graph(&empty);
  Status status = ReadToro(text, &graph);
  ASSERT_FALSE(status.ok());
  EXPECT_THAT(
      status.message(),
      HasSubstr(
          "inline.graph:1: VERTEX2: needs variable type VERTEX_SE2, which is not registered"));
  EXPECT_TRUE(graph.vertices().empty());
  // With the pose variables but no factors, the edge line names what it needs.
  FactorRegistry variables_only;
  for (const std::string& tag : CoreTestRegistry().VariableTags()) {
    ASSERT_TRUE(variables_only.Register(*CoreTestRegistry().FindVariable(tag)).ok());
  }
  PoseGraph poses(&variables_only);
  status = ReadToro(text, &poses);
  ASSERT_FALSE(status.ok());
  EXPECT_THAT(
      status.message(),
      HasSubstr("inline.graph:3: EDGE2: needs the relative-pose factor type of VERTEX_SE2"));
  EXPECT_TRUE(poses.vertices().empty());
}

}  // namespace
}  // namespace cairn
