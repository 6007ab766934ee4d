// cairn's gauge rule (gauge.h) as a table of cases, and GaugeInputOf on a graph read from a file.
#include "cairn/solvers/gauge.h"

#include <algorithm>
#include <ostream>
#include <string>
#include <utility>
#include <vector>

#include "builtin_test_util.h"
#include "gtest/gtest.h"

namespace cairn {
namespace {

constexpr GaugeHold kNo = GaugeHold::kNothing;
constexpr GaugeHold kWhole = GaugeHold::kWhole;
constexpr GaugeHold kRot = GaugeHold::kRotation;

// One case of the rule: nodes (their ids, all with the same position priors to anchor), links
// and absolute factors, and what the rule must choose. Built by Chain or Nodes and the setters
// below, which name what each case changes from an unanchored graph without FIX.
struct GaugeCase {
  std::string name;
  std::vector<VertexId> ids;
  int priors_to_anchor = 2;  // 2 (SE2) or 3 (SE3), for every node
  std::vector<std::vector<int>> links;
  std::vector<int> fixed;  // node indices
  std::vector<GaugeInput::AbsoluteFactor> absolutes;
  std::vector<GaugeHold> hold;      // expected, per node
  std::vector<int> roots;           // expected, per component in order
  std::vector<bool> anchored;       // expected, per component (empty: none anchored)
  int position_prior_vertices = 0;  // expected, of the first component

  GaugeCase& Fixed(std::vector<int> nodes) {
    fixed = std::move(nodes);
    return *this;
  }
  GaugeCase& FullPrior(int node) {
    absolutes.push_back({node, /*position_only=*/false, /*position_size=*/0});
    return *this;
  }
  GaugeCase& PositionPriors(const std::vector<int>& nodes) {
    for (int node : nodes) absolutes.push_back({node, /*position_only=*/true, /*position_size=*/0});
    return *this;
  }
  GaugeCase& Holds(std::vector<GaugeHold> expected_hold, std::vector<int> expected_roots) {
    hold = std::move(expected_hold);
    roots = std::move(expected_roots);
    return *this;
  }
  GaugeCase& Anchored(std::vector<bool> expected) {
    anchored = std::move(expected);
    return *this;
  }
  GaugeCase& PositionPriorVertices(int expected) {
    position_prior_vertices = expected;
    return *this;
  }
};

GaugeCase Nodes(std::string name, std::vector<VertexId> ids, std::vector<std::vector<int>> links,
                int priors_to_anchor = 2) {
  GaugeCase c;
  c.name = std::move(name);
  c.ids = std::move(ids);
  c.links = std::move(links);
  c.priors_to_anchor = priors_to_anchor;
  return c;
}

// Three nodes in a chain, 0 - 1 - 2.
GaugeCase Chain(std::string name, std::vector<VertexId> ids, int priors_to_anchor = 2) {
  return Nodes(std::move(name), std::move(ids), {{0, 1}, {1, 2}}, priors_to_anchor);
}

// Named in test output by its case name (not gtest's byte dump).
void PrintTo(const GaugeCase& c, std::ostream* out) { *out << c.name; }

GaugeInput InputOf(const GaugeCase& c) {
  GaugeInput input;
  for (VertexId id : c.ids) {
    GaugeInput::Node node;
    node.id = id;
    node.position_priors_to_anchor = c.priors_to_anchor;
    input.nodes.push_back(node);
  }
  for (int i : c.fixed) input.nodes[i].fixed = true;
  input.links = c.links;
  input.absolutes = c.absolutes;
  return input;
}

const std::vector<GaugeCase>& Cases() {
  static const std::vector<GaugeCase> cases = {
      Chain("ChainHoldsItsLowestId", {5, 3, 9}).Holds({kNo, kWhole, kNo}, {1}),
      Chain("FixedVertexReplacesTheLowestId", {5, 3, 9}).Fixed({2}).Holds({kNo, kNo, kWhole}, {2}),
      Chain("EveryFixedVertexIsHeldAndTheLowestLeads", {5, 3, 9})
          .Fixed({0, 2})
          .Holds({kWhole, kNo, kWhole}, {0}),
      Chain("FullPriorAnchors", {1, 2, 3})
          .FullPrior(2)
          .Holds({kNo, kNo, kNo}, {0})
          .Anchored({true}),
      Nodes("FixedVertexStaysHeldBesideAPrior", {1, 2}, {{0, 1}})
          .Fixed({1})
          .FullPrior(0)
          .Holds({kNo, kWhole}, {1})
          .Anchored({true}),
      Chain("FixedVertexSuppressesTheRotationHold", {1, 2, 3})
          .Fixed({1})
          .PositionPriors({2})
          .Holds({kNo, kWhole, kNo}, {1})
          .Anchored({false})
          .PositionPriorVertices(1),
      Chain("OnePositionPriorHoldsTheRotation", {1, 2, 3})
          .PositionPriors({2})
          .Holds({kRot, kNo, kNo}, {0})
          .PositionPriorVertices(1),
      Chain("TwoPlanarPositionPriorsAnchor", {1, 2, 3})
          .PositionPriors({1, 2})
          .Holds({kNo, kNo, kNo}, {0})
          .Anchored({true})
          .PositionPriorVertices(2),
      Chain("PriorsOnOneVertexCountOnce", {1, 2, 3})
          .PositionPriors({2, 2})
          .Holds({kRot, kNo, kNo}, {0})
          .PositionPriorVertices(1),
      Chain("TwoSpatialPositionPriorsDoNotAnchor", {1, 2, 3}, /*priors_to_anchor=*/3)
          .PositionPriors({1, 2})
          .Holds({kRot, kNo, kNo}, {0})
          .PositionPriorVertices(2),
      Chain("ThreeSpatialPositionPriorsAnchor", {1, 2, 3}, /*priors_to_anchor=*/3)
          .PositionPriors({0, 1, 2})
          .Holds({kNo, kNo, kNo}, {0})
          .Anchored({true})
          .PositionPriorVertices(3),
      Nodes("EachComponentHasItsOwnGauge", {8, 1, 7, 2}, {{0, 2}, {1, 3}})
          .FullPrior(0)
          .Holds({kNo, kWhole, kNo, kNo}, {1, 2})
          .Anchored({false, true}),
      Nodes("IsolatedVertexIsItsOwnComponent", {4, 1, 2}, {{1, 2}})
          .Holds({kWhole, kWhole, kNo}, {1, 0}),
      Nodes("ALinkOfThreeJoinsThem", {4, 1, 2}, {{0, 1, 2}}).Holds({kNo, kWhole, kNo}, {1}),
  };
  return cases;
}

class GaugeRuleTest : public ::testing::TestWithParam<GaugeCase> {};

TEST_P(GaugeRuleTest, HoldsWhatTheRuleSays) {
  const GaugeCase& c = GetParam();
  const GaugeChoice choice = ChooseGauge(InputOf(c));
  EXPECT_EQ(choice.hold, c.hold);
  std::vector<int> roots;
  for (const GaugeChoice::Component& component : choice.components) roots.push_back(component.root);
  EXPECT_EQ(roots, c.roots);
  for (size_t k = 0; k < choice.components.size(); ++k) {
    const GaugeChoice::Component& component = choice.components[k];
    EXPECT_EQ(component.anchored, k < c.anchored.size() && c.anchored[k]) << "component " << k;
    bool has_fixed = false;
    for (int node : component.nodes)
      has_fixed = has_fixed || std::count(c.fixed.begin(), c.fixed.end(), node) > 0;
    EXPECT_EQ(component.has_fixed, has_fixed) << "component " << k;
  }
  EXPECT_EQ(choice.components.front().position_prior_vertices, c.position_prior_vertices);
  for (const GaugeChoice::Component& component : choice.components) {
    for (size_t k = 1; k < component.nodes.size(); ++k) {
      EXPECT_LT(c.ids[component.nodes[k - 1]], c.ids[component.nodes[k]])
          << "members by ascending id";
    }
  }
}

INSTANTIATE_TEST_SUITE_P(Cases, GaugeRuleTest, ::testing::ValuesIn(Cases()),
                         [](const ::testing::TestParamInfo<GaugeCase>& info) {
                           return info.param.name;
                         });

TEST(GaugeInputOfTest, TakesLinksAndAbsoluteFactorsFromTheRegistry) {
  const PoseGraph graph = testing::GraphFromText(
      "VERTEX_SE2 4 0 0 0\n"
      "VERTEX_SE2 2 1 0 0\n"
      "VERTEX_SE2 9 2 0 0\n"
      "EDGE_SE2 4 2 1 0 0 1 0 0 1 0 1\n"
      "EDGE_PRIOR_SE2_XY 9 2 0 1 0 1\n"
      "FIX 9\n");
  const GaugeInput input = GaugeInputOf(graph);
  ASSERT_EQ(input.nodes.size(), 3u);
  EXPECT_EQ(input.nodes[2].id, 9);
  EXPECT_TRUE(input.nodes[2].fixed);
  EXPECT_EQ(input.nodes[0].position_priors_to_anchor, 2);
  ASSERT_EQ(input.links.size(), 1u);
  EXPECT_EQ(input.links[0], (std::vector<int>{0, 1}));
  ASSERT_EQ(input.absolutes.size(), 1u);
  EXPECT_EQ(input.absolutes[0].node, 2);
  EXPECT_TRUE(input.absolutes[0].position_only);
  const GaugeChoice choice = ChooseGauge(input);
  EXPECT_EQ(choice.hold, (std::vector<GaugeHold>{kNo, kWhole, kWhole}));
}

TEST(GaugeInputOfTest, SpatialVerticesNeedThreePositionPriors) {
  const PoseGraph graph = testing::GraphFromText(
      "VERTEX_SE3:QUAT 0 0 0 0 0 0 0 1\n"
      "VERTEX_SE3:QUAT 1 1 0 0 0 0 0 1\n"
      "EDGE_SE3:QUAT 0 1 1 0 0 0 0 0 1 1 0 0 0 0 0 1 0 0 0 0 1 0 0 0 1 0 0 1 0 1\n"
      "EDGE_SE3_XYZ_PRIOR 0 0 0 0 0 1 0 0 1 0 1\n"
      "EDGE_SE3_XYZ_PRIOR 1 0 1 0 0 1 0 0 1 0 1\n");
  const GaugeInput input = GaugeInputOf(graph);
  ASSERT_EQ(input.nodes.size(), 2u);
  EXPECT_EQ(input.nodes[0].position_priors_to_anchor, 3);
  const GaugeChoice choice = ChooseGauge(input);
  EXPECT_EQ(choice.hold, (std::vector<GaugeHold>{kRot, kNo}));
  EXPECT_FALSE(choice.components.front().anchored);
  EXPECT_EQ(choice.components.front().position_prior_vertices, 2);
}

TEST(GaugeRuleTest, TheGaugeVertexIsTheLowestIdThatHoldsTheGauge) {
  // Node 0 (id 1) is a landmark: the lowest id, but holding it leaves the rotation about it free.
  GaugeInput input;
  input.nodes = {{1, false, 2}, {2, false, 2}, {3, false, 2}};
  input.nodes[0].holds_gauge = false;
  input.nodes[0].is_pose = false;
  input.links = {{1, 0}, {1, 2}};
  GaugeChoice choice = ChooseGauge(input);
  EXPECT_EQ(choice.hold, (std::vector<GaugeHold>{kNo, kWhole, kNo}));
  EXPECT_EQ(choice.components.front().root, 1);
  // A component of landmarks only holds its lowest id whole; there is no rotation to hold alone.
  input.nodes[1].holds_gauge = input.nodes[2].holds_gauge = false;
  input.nodes[1].is_pose = input.nodes[2].is_pose = false;
  input.absolutes = {{2, true, 2}};
  choice = ChooseGauge(input);
  EXPECT_EQ(choice.hold, (std::vector<GaugeHold>{kWhole, kNo, kNo}));
}

TEST(GaugeRuleTest, ThePriorsPositionSizeSaysHowManyVerticesAnchor) {
  // Nodes that say 3 (spatial), priors that say 2: the priors' size decides.
  GaugeInput input;
  input.nodes = {{1, false, 3}, {2, false, 3}, {3, false, 3}};
  input.links = {{0, 1}, {1, 2}};
  input.absolutes = {{1, true, 2}, {2, true, 2}};
  EXPECT_TRUE(ChooseGauge(input).components.front().anchored);
  input.absolutes = {{1, true, 3}, {2, true, 3}};
  EXPECT_FALSE(ChooseGauge(input).components.front().anchored);
}

TEST(GaugeInputOfTest, LandmarksDoNotHoldTheGauge) {
  const PoseGraph graph = testing::GraphFromText(
      "VERTEX_XY 0 1 1\n"
      "VERTEX_SE2 1 0 0 0\n"
      "VERTEX_SE2 2 1 0 0\n"
      "EDGE_SE2 1 2 1 0 0 1 0 0 1 0 1\n"
      "EDGE_SE2_XY 1 0 1 1 1 0 1\n"
      "EDGE_PRIOR_SE2_XY 2 1 0 1 0 1\n");
  const GaugeInput input = GaugeInputOf(graph);
  ASSERT_EQ(input.nodes.size(), 3u);
  EXPECT_FALSE(input.nodes[0].holds_gauge);
  EXPECT_FALSE(input.nodes[0].is_pose);
  EXPECT_TRUE(input.nodes[1].holds_gauge);
  EXPECT_TRUE(input.nodes[1].is_pose);
  ASSERT_EQ(input.absolutes.size(), 1u);
  EXPECT_EQ(input.absolutes[0].position_size, 2);
  const GaugeChoice choice = ChooseGauge(input);
  // One position prior: the gauge pose (id 1, not the landmark 0) keeps only its rotation.
  EXPECT_EQ(choice.hold, (std::vector<GaugeHold>{kNo, kRot, kNo}));
  EXPECT_EQ(choice.components.front().root, 1);
}

}  // namespace
}  // namespace cairn
