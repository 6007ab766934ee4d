// Variable types: registration rules (sizes, manifold, tags shared with factor types, merging),
// NormalizeEstimate, the default vertex line layout and a custom one, PoseGraph's use of the
// type (unknown tag, ambient size, normalization), and the spanning tree composing along a
// relative_pose factor with the variable type's compose/inverse; on the rail type below and the
// core's test types (core_test_util.h). The built-in variable types are tested in
// tests/factors/builtin_variables_test.cc.
#include "cairn/core/variable_type.h"

#include <cmath>
#include <limits>
#include <memory>
#include <sstream>
#include <string>
#include <string_view>
#include <vector>

#include <ceres/autodiff_cost_function.h>

#include "cairn/core/factor_registry.h"
#include "cairn/core/g2o_vertex.h"
#include "cairn/core/manifolds.h"
#include "cairn/core/pose_graph.h"
#include "cairn/core/spanning_tree.h"
#include "cairn/core/text_fields.h"
#include "core_test_util.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "test_util.h"

namespace cairn {
namespace {

using ::testing::ElementsAre;
using ::testing::HasSubstr;

// A position on a rail: one metre value, composing by addition (a 1D "pose").
VariableType RailType() {
  VariableType type;
  type.name = "rail";
  type.tag = "VERTEX_RAIL";
  type.ambient_size = 1;
  type.tangent_size = 1;
  type.compose = [](const double* a, const double* b, double* a_b) { a_b[0] = a[0] + b[0]; };
  type.inverse = [](const double* a, double* a_inverse) { a_inverse[0] = -a[0]; };
  type.holds_gauge = true;
  return type;
}

struct RailError {
  template <typename T>
  bool operator()(const T* a, const T* b, T* residual) const {
    residual[0] = sqrt_information * (b[0] - a[0] - measured);
    return true;
  }
  double measured;
  double sqrt_information;
};

// "EDGE_RAIL a b d" + 1 information entry: b - a = d. relative_pose, no predict functions.
FactorType RailEdgeType() {
  FactorType type;
  type.name = "rail_edge";
  type.tag = "EDGE_RAIL";
  type.vertex_types = {"VERTEX_RAIL", "VERTEX_RAIL"};
  type.measurement_size = 1;
  type.error_size = 1;
  type.relative_pose = true;
  type.make_cost = [](const Factor& factor) -> std::unique_ptr<ceres::CostFunction> {
    return std::make_unique<ceres::AutoDiffCostFunction<RailError, 1, 1, 1>>(
        new RailError{factor.measurement[0], std::sqrt(factor.information(0, 0))});
  };
  return type;
}

TEST(VariableTypeTest, RegistrationRejectsInconsistentTypes) {
  FactorRegistry registry;
  ASSERT_TRUE(registry.Register(RailType()).ok());
  EXPECT_THAT(registry.Register(RailType()).message(),
              HasSubstr("variable tag 'VERTEX_RAIL' is already registered"));
  const auto rejects = [&registry](VariableType type, const std::string& why) {
    const Status status = registry.Register(std::move(type));
    EXPECT_FALSE(status.ok()) << why;
    EXPECT_THAT(status.message(), HasSubstr(why));
  };
  VariableType type = RailType();
  type.tag = "";
  rejects(type, "empty tag");
  for (const char* tag : {"FIX", "PARAMS_SE3OFFSET", "#V", "TWO WORDS"}) {
    type = RailType();
    type.tag = tag;
    rejects(type, "reserved or not a single word");
  }
  type = RailType();
  type.tag = "V0";
  type.ambient_size = 0;
  rejects(type, "invalid sizes");
  type.ambient_size = kMaxVertexAmbientSize + 1;
  type.tangent_size = 1;
  rejects(type, "invalid sizes");
  type.ambient_size = 2;
  type.tangent_size = 3;
  rejects(type, "invalid sizes");
  type.tangent_size = 1;  // no manifold: must be Euclidean
  rejects(type, "manifold");
  type = RailType();
  type.tag = "V1";
  type.ambient_size = 3;
  type.tangent_size = 3;
  type.manifold = std::make_shared<SE3Manifold>();  // 7 / 6
  rejects(type, "manifold");
  type = RailType();
  type.tag = "V2";
  type.identity = {0.0, 1.0};
  rejects(type, "identity");
  type.identity = {std::nan("")};
  rejects(type, "identity");
  type = RailType();
  type.tag = "V3";
  type.inverse = nullptr;
  rejects(type, "only one of compose and inverse");
  type = RailType();
  type.tag = "V4";
  type.parse = [](const std::vector<std::string_view>&, double*) { return Status::Ok(); };
  rejects(type, "parse but not write");
  EXPECT_THAT(registry.VariableTags(), ElementsAre("VERTEX_RAIL"));
}

TEST(VariableTypeTest, VariableAndFactorTagsShareOneNamespace) {
  FactorRegistry registry;
  ASSERT_TRUE(registry.Register(RailType()).ok());
  FactorType edge = RailEdgeType();
  edge.tag = "VERTEX_RAIL";
  EXPECT_THAT(registry.Register(edge).message(),
              HasSubstr("already registered (by variable type 'rail')"));
  ASSERT_TRUE(registry.Register(RailEdgeType()).ok());
  VariableType variable = RailType();
  variable.tag = "EDGE_RAIL";
  EXPECT_THAT(registry.Register(variable).message(),
              HasSubstr("already registered (by factor type 'rail_edge')"));
  // A second relative-pose factor type of a variable type registers; readers keep the first.
  FactorType second = RailEdgeType();
  second.tag = "EDGE_A_RAIL";  // sorts first: the registration order decides, not the tag
  EXPECT_TRUE(registry.Register(second).ok());
  EXPECT_EQ(registry.FindRelativePoseFactor("VERTEX_RAIL")->tag, "EDGE_RAIL");
  FactorType bad = RailEdgeType();
  bad.tag = "EDGE_RAIL_MIXED";
  bad.vertex_types = {"VERTEX_RAIL", kVertexSE2Tag};
  EXPECT_THAT(registry.Register(bad).message(), HasSubstr("relative_pose but not binary"));
  // A factor may name a variable type that is not registered (yet).
  FactorType later = RailEdgeType();
  later.tag = "EDGE_LATER";
  later.relative_pose = false;
  later.vertex_types = {"VERTEX_LATER"};
  EXPECT_TRUE(registry.Register(later).ok());
  later.tag = "EDGE_EMPTY";
  later.vertex_types = {""};
  EXPECT_THAT(registry.Register(later).message(), HasSubstr("empty vertex type tag"));
}

TEST(VariableTypeTest, MergeFromMovesVariablesTooOrNothing) {
  FactorRegistry target;
  ASSERT_TRUE(testing::RegisterCoreTestTypes(&target).ok());
  const std::vector<std::string> variables = target.VariableTags();
  const std::vector<std::string> factors = target.Tags();
  FactorRegistry clashing;
  ASSERT_TRUE(clashing.Register(RailType()).ok());
  ASSERT_TRUE(clashing.Register(testing::TestPointType()).ok());  // a tag of target's
  EXPECT_THAT(target.MergeFrom(&clashing).message(),
              HasSubstr("variable tag 'VERTEX_TEST_POINT' is already registered"));
  EXPECT_EQ(target.VariableTags(), variables);
  EXPECT_THAT(clashing.VariableTags(), ElementsAre("VERTEX_RAIL", "VERTEX_TEST_POINT"));
  // A factor tag against a variable tag; a second relative-pose factor of a type merges, after
  // the registry's own.
  FactorRegistry named_like_a_vertex;
  FactorType edge = RailEdgeType();
  edge.tag = testing::kTestPointTag;
  edge.relative_pose = false;
  ASSERT_TRUE(named_like_a_vertex.Register(edge).ok());
  EXPECT_THAT(target.MergeFrom(&named_like_a_vertex).message(),
              HasSubstr("by variable type 'point'"));
  EXPECT_EQ(target.Tags(), factors);
  FactorRegistry second_relative;
  FactorType se2 = *target.Find("EDGE_TEST_SE2");
  se2.tag = "EDGE_TEST_SE2_AGAIN";
  ASSERT_TRUE(second_relative.Register(se2).ok());
  ASSERT_TRUE(target.MergeFrom(&second_relative).ok());
  EXPECT_EQ(target.FindRelativePoseFactor(kVertexSE2Tag)->tag, "EDGE_TEST_SE2");
  EXPECT_EQ(second_relative.FindRelativePoseFactor(kVertexSE2Tag), nullptr);

  FactorRegistry rail;
  ASSERT_TRUE(rail.Register(RailType()).ok());
  ASSERT_TRUE(rail.Register(RailEdgeType()).ok());
  ASSERT_TRUE(target.MergeFrom(&rail).ok());
  EXPECT_NE(target.FindVariable("VERTEX_RAIL"), nullptr);
  EXPECT_NE(target.FindRelativePoseFactor("VERTEX_RAIL"), nullptr);
  EXPECT_TRUE(rail.VariableTags().empty());
  EXPECT_TRUE(rail.Tags().empty());
}

TEST(VariableTypeTest, NormalizeEstimateChecksFinitenessThenTheTypesRule) {
  const VariableType se3 = testing::TestPoseSE3Type();
  double unit[7] = {1, 2, 3, 0, 0, 0, 1};
  ASSERT_TRUE(NormalizeEstimate(se3, unit).ok());
  EXPECT_EQ(unit[6], 1.0);
  double scaled[7] = {1, 2, 3, 0, 0, 0, 2};
  ASSERT_TRUE(NormalizeEstimate(se3, scaled).ok());
  EXPECT_EQ(scaled[6], 1.0);
  double zero[7] = {1, 2, 3, 0, 0, 0, 0};
  EXPECT_THAT(NormalizeEstimate(se3, zero).message(), HasSubstr("quaternion is zero"));
  double nan[7] = {1, std::nan(""), 3, 0, 0, 0, 1};
  EXPECT_THAT(NormalizeEstimate(se3, nan).message(), HasSubstr("not finite"));
  // Only the ambient entries are looked at.
  const VariableType xy = testing::TestPointType();
  double point[3] = {1, 2, std::numeric_limits<double>::infinity()};
  EXPECT_TRUE(NormalizeEstimate(xy, point).ok());
  point[1] = std::numeric_limits<double>::infinity();
  EXPECT_FALSE(NormalizeEstimate(xy, point).ok());
}

TEST(VariableTypeTest, DefaultLayoutParsesAndWrites) {
  const VariableType xy = testing::TestPointType();
  Vertex vertex;
  ASSERT_TRUE(ParseG2oVertex(xy, SplitFields("7 1.5 -2"), &vertex).ok());
  EXPECT_EQ(vertex.id, 7);
  EXPECT_EQ(vertex.tag, "VERTEX_TEST_POINT");
  EXPECT_EQ(vertex.estimate[0], 1.5);
  EXPECT_EQ(vertex.estimate[1], -2.0);
  EXPECT_EQ(WriteVariableFields(xy, vertex.estimate.data()), "1.5 -2");
  EXPECT_THAT(ParseG2oVertex(xy, SplitFields("7 1.5"), &vertex).message(),
              HasSubstr("expected 3 fields after the tag (id and 2 values), got 2"));
  EXPECT_THAT(ParseG2oVertex(xy, SplitFields("7 1.5 nan"), &vertex).message(), HasSubstr("nan"));
  EXPECT_FALSE(ParseG2oVertex(xy, SplitFields("x 1.5 2"), &vertex).ok());
  double values[2];
  EXPECT_THAT(ParseVariableFields(xy, SplitFields("1 2 3"), values).message(),
              HasSubstr("expected 2 values after the id, got 3"));
}

// A variable whose file line holds an angle in degrees while its estimate is in radians.
TEST(VariableTypeTest, CustomLayoutReadsAndWritesThroughTheGraph) {
  FactorRegistry registry;
  VariableType heading;
  heading.name = "heading";
  heading.tag = "VERTEX_HEADING_DEG";
  heading.ambient_size = 1;
  heading.tangent_size = 1;
  heading.parse = [](const std::vector<std::string_view>& fields, double* estimate) {
    if (fields.size() != 1) return Status::InvalidArgument("expected one angle in degrees");
    CAIRN_RETURN_IF_ERROR(ParseFiniteDouble(fields[0], estimate));
    estimate[0] *= M_PI / 180.0;
    return Status::Ok();
  };
  heading.write = [](const double* estimate) { return FormatDouble(estimate[0] * 180.0 / M_PI); };
  ASSERT_TRUE(registry.Register(heading).ok());
  PoseGraph graph(&registry);
  ASSERT_TRUE(testing::ReadsInto("VERTEX_HEADING_DEG 3 90\n", &graph));
  EXPECT_DOUBLE_EQ(graph.vertices()[0].estimate[0], M_PI / 2);
  const double turned = M_PI;
  ASSERT_TRUE(graph.SetEstimate(3, &turned).ok());
  std::ostringstream out;
  WriteG2oToStream(graph, out);
  EXPECT_EQ(out.str(), "VERTEX_HEADING_DEG 3 180\n");
  PoseGraph bad(&registry);
  EXPECT_THAT(testing::ReadText("VERTEX_HEADING_DEG\n", &bad).message(),
              HasSubstr("inline.g2o:1: VERTEX_HEADING_DEG: expected an id and values"));
  EXPECT_THAT(testing::ReadText("VERTEX_HEADING_DEG 3\n", &bad).message(),
              HasSubstr("inline.g2o:1: VERTEX_HEADING_DEG: expected one angle in degrees"));
  EXPECT_THAT(testing::ReadText("VERTEX_HEADING_DEG 3 1 2\n", &bad).message(),
              HasSubstr("expected one angle in degrees"));
}

TEST(VariableTypeTest, GraphStoresTheTypesAmbientSizeNormalized) {
  PoseGraph graph(&testing::CoreTestRegistry());
  const double point[2] = {1.5, -2.5};
  ASSERT_TRUE(graph.AddVertex(4, testing::kTestPointTag, point).ok());
  const Vertex& vertex = *graph.FindVertex(4);
  EXPECT_EQ(vertex.tag, "VERTEX_TEST_POINT");
  EXPECT_EQ(vertex.estimate[0], 1.5);
  EXPECT_EQ(vertex.estimate[1], -2.5);
  EXPECT_EQ(vertex.estimate[2], 0.0);  // not read
  EXPECT_EQ(&graph.VariableTypeOf(vertex),
            testing::CoreTestRegistry().FindVariable(testing::kTestPointTag));
  const double pose[7] = {0, 0, 0, 0, 0, 0, 3};
  ASSERT_TRUE(graph.AddVertex(5, kVertexSE3Tag, pose).ok());
  EXPECT_EQ(graph.FindVertex(5)->estimate[6], 1.0);
  const Status unknown = graph.AddVertex(6, "VERTEX_NOPE", point);
  EXPECT_THAT(unknown.message(), HasSubstr("vertex 6: unknown variable tag 'VERTEX_NOPE'"));
  Vertex untagged;
  untagged.id = 7;
  EXPECT_THAT(graph.AddVertex(untagged).message(), HasSubstr("unknown variable tag ''"));
  EXPECT_EQ(graph.vertices().size(), 2u);
  // The factor names the types it needs by their names.
  Factor observation;
  observation.tag = "EDGE_TEST_SEEN";
  observation.vertices = {5, 4};
  observation.measurement = {1, 0};
  observation.information = Eigen::Matrix2d::Identity();
  EXPECT_THAT(graph.AddFactor(observation).message(),
              HasSubstr("EDGE_TEST_SEEN needs an SE2 vertex, but vertex 5 is SE3"));
  // CheckPoseVertices names the first vertex that is not a pose.
  EXPECT_THAT(
      CheckPoseVertices(graph, "chordal initialization").message(),
      HasSubstr(
          "chordal initialization needs pose vertices (VERTEX_SE2, VERTEX_SE3:QUAT), vertex 4 is "
          "VERTEX_TEST_POINT"));
}

// A plugin-style variable whose relative factor has no predict functions: the spanning tree
// composes with the variable type's compose and inverse, forward and backward.
TEST(VariableTypeTest, SpanningTreeComposesAlongRelativePoseFactorsOfTheType) {
  FactorRegistry registry;
  ASSERT_TRUE(registry.Register(RailType()).ok());
  ASSERT_TRUE(registry.Register(RailEdgeType()).ok());
  PoseGraph graph(&registry);
  // 0 -> 1 forward (+2), 2 -> 1 backward (1 = 2 + 0.5 ... so 2 = 1 - 0.5), 3 from 2 (+1).
  ASSERT_TRUE(
      testing::ReadsInto("EDGE_RAIL 0 1 2 1\n"
                         "EDGE_RAIL 2 1 0.5 1\n"
                         "EDGE_RAIL 2 3 1 1\n",
                         &graph));
  EXPECT_EQ(graph.FindVertex(0)->estimate[0], 0.0);
  EXPECT_EQ(graph.FindVertex(1)->estimate[0], 2.0);
  EXPECT_EQ(graph.FindVertex(2)->estimate[0], 1.5);
  EXPECT_EQ(graph.FindVertex(3)->estimate[0], 2.5);
}

}  // namespace
}  // namespace cairn
