// BuildCycleBasis on graphs of known cycle structure: a tree (no loops), a triangle, multi-edges
// between one pair, two components, the FIX'd root; L = E - N + C, every loop starts with its
// loop factor forward, and each loop's steps compose to the identity for consistent poses. The
// short basis: the same forest and loop factors, loops no longer, independent (rank over GF(2)),
// a lattice's faces.
#include "cairn/solvers/cycle_basis.h"

#include <algorithm>
#include <cstdint>
#include <random>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include "cairn/core/pose.h"
#include "gtest/gtest.h"
#include "simulation_test_util.h"

namespace cairn {
namespace {

// A graph of SE2 vertices at random poses, with EDGE_SE2 factors measured exactly.
class Builder {
 public:
  explicit Builder(int vertices) : graph_(&testing::BuiltinRegistry()), rng_(5) {
    for (int i = 0; i < vertices; ++i) {
      const SE2 pose(testing::Uniform(&rng_, -5, 5), testing::Uniform(&rng_, -5, 5),
                     testing::Uniform(&rng_, -3, 3));
      double xyt[3];
      pose.ToArray(xyt);
      EXPECT_TRUE(graph_.AddVertex(i * 10, VertexKind::kSE2, xyt).ok());  // ids 0, 10, 20, ...
    }
  }
  void Edge(int a, int b) {
    Factor factor;
    factor.tag = "EDGE_SE2";
    factor.vertices = {a * 10, b * 10};
    factor.measurement.resize(3);
    Pose(a).Between(Pose(b)).ToArray(factor.measurement.data());
    factor.information = Eigen::Matrix3d::Identity();
    EXPECT_TRUE(graph_.AddFactor(factor).ok());
  }
  void Edges(const std::vector<std::pair<int, int>>& edges) {
    for (const auto& [a, b] : edges) Edge(a, b);
  }
  SE2 Pose(int index) const { return SE2::FromArray(graph_.vertices()[index].estimate.data()); }
  PoseGraph* graph() { return &graph_; }

 private:
  PoseGraph graph_;
  std::mt19937 rng_;
};

// A simulated Manhattan world of `pose_count` poses with nearly exact measurements: its loops
// close to ~1e-6.
PoseGraph NearlyExactManhattan(int pose_count) {
  SimulationOptions options;
  options.world = World::kManhattan;
  options.pose_count = pose_count;
  options.translation_sigma = 1e-9;
  options.rotation_sigma = 1e-9;
  return testing::Simulated(options);
}

// Both cycle bases of `graph`.
void BuildBothBases(const PoseGraph& graph, CycleBasis* fundamental, CycleBasis* short_cycles) {
  ASSERT_TRUE(BuildCycleBasis(graph, fundamental, CycleBasisKind::kFundamental).ok());
  ASSERT_TRUE(BuildCycleBasis(graph, short_cycles, CycleBasisKind::kShortCycles).ok());
}

// Composes the steps' relative poses (the measurements, exact here).
SE2 Compose(const PoseGraph& graph, const std::vector<CycleStep>& steps) {
  SE2 product;
  for (const CycleStep& step : steps) {
    const SE2 y = SE2::FromArray(graph.factors()[step.factor].measurement.data());
    product = product * (step.forward ? y : y.Inverse());
  }
  return product;
}

void ExpectLoopsClose(const PoseGraph& graph, const CycleBasis& basis) {
  ASSERT_EQ(basis.loops.size(), basis.loop_factors.size());
  for (size_t l = 0; l < basis.loops.size(); ++l) {
    ASSERT_FALSE(basis.loops[l].empty());
    EXPECT_EQ(basis.loops[l][0].factor, basis.loop_factors[l]);
    EXPECT_TRUE(basis.loops[l][0].forward);
    std::set<int> seen;
    for (const CycleStep& step : basis.loops[l])
      EXPECT_TRUE(seen.insert(step.factor).second) << "edge repeated";
    const SE2 product = Compose(graph, basis.loops[l]);
    EXPECT_NEAR(product.t.norm(), 0.0, 1e-9) << "loop " << l;
    EXPECT_NEAR(WrapAngle(product.theta), 0.0, 1e-9) << "loop " << l;
  }
}

TEST(CycleBasisTest, TreeHasNoLoops) {
  Builder b(5);
  b.Edges({{0, 1}, {1, 2}, {3, 1}, {3, 4}});
  CycleBasis basis;
  ASSERT_TRUE(BuildCycleBasis(*b.graph(), &basis).ok());
  EXPECT_TRUE(basis.loops.empty());
  EXPECT_EQ(basis.tree_factors.size(), 4u);
  EXPECT_EQ(basis.roots, std::vector<int>{0});
  // Tree paths compose to X_from^-1 X_to.
  std::vector<CycleStep> path;
  ASSERT_TRUE(basis.TreePath(2, 4, &path));
  EXPECT_EQ(path.size(), 3u);
  const SE2 expected = b.Pose(2).Between(b.Pose(4));
  const SE2 got = Compose(*b.graph(), path);
  EXPECT_NEAR((got.t - expected.t).norm(), 0.0, 1e-9);
  EXPECT_NEAR(WrapAngle(got.theta - expected.theta), 0.0, 1e-9);
}

TEST(CycleBasisTest, TriangleAndSquareWithChord) {
  Builder b(4);
  b.Edges({{0, 1}, {1, 2}, {2, 3}, {3, 0}});
  b.Edge(2, 0);  // chord
  CycleBasis basis;
  ASSERT_TRUE(BuildCycleBasis(*b.graph(), &basis).ok());
  EXPECT_EQ(basis.loops.size(), 5u - 4u + 1u);
  ExpectLoopsClose(*b.graph(), basis);
}

TEST(CycleBasisTest, MultiEdgesAreTwoStepLoops) {
  Builder b(3);
  b.Edges({{0, 1}, {0, 1}, {1, 0}, {1, 2}});
  CycleBasis basis;
  ASSERT_TRUE(BuildCycleBasis(*b.graph(), &basis).ok());
  ASSERT_EQ(basis.loops.size(), 2u);
  for (const auto& loop : basis.loops) EXPECT_EQ(loop.size(), 2u);
  // Edge 1 (0 -> 1) parallel to tree edge 0 (0 -> 1): 0 -> 1, then the tree edge back, backward.
  EXPECT_EQ(basis.loops[0][1].factor, 0);
  EXPECT_FALSE(basis.loops[0][1].forward);
  // Edge 2 (1 -> 0), antiparallel: 1 -> 0, then the tree edge 0 -> 1, forward.
  EXPECT_EQ(basis.loops[1][1].factor, 0);
  EXPECT_TRUE(basis.loops[1][1].forward);
  ExpectLoopsClose(*b.graph(), basis);
}

TEST(CycleBasisTest, SeveralComponentsAndFixedRoot) {
  Builder b(7);
  b.Edges({{0, 1}, {1, 2}, {2, 0}, {3, 4}, {4, 5}, {5, 3}, {5, 4}});
  // vertex 6 is isolated: no component in the basis
  ASSERT_TRUE(b.graph()->SetFixed(40, true).ok());
  CycleBasis basis;
  ASSERT_TRUE(BuildCycleBasis(*b.graph(), &basis).ok());
  EXPECT_EQ(basis.roots, (std::vector<int>{0, 4}));  // FIX'd vertex id 40 roots the second
  EXPECT_EQ(basis.component[6], -1);
  EXPECT_EQ(basis.loops.size(), 7u - 6u + 2u);  // E - N + C over the 6 connected vertices
  EXPECT_EQ(basis.tree_factors.size(), 4u);
  ExpectLoopsClose(*b.graph(), basis);
  std::vector<CycleStep> path;
  EXPECT_FALSE(basis.TreePath(0, 3, &path));  // different components
}

TEST(CycleBasisTest, SimulatedGraphLoopCountAndClosure) {
  const PoseGraph graph = NearlyExactManhattan(400);
  CycleBasis basis;
  ASSERT_TRUE(BuildCycleBasis(graph, &basis).ok());
  const size_t e = graph.factors().size(), n = graph.vertices().size();
  ASSERT_GT(e, n);
  EXPECT_EQ(basis.loops.size(), e - n + 1);
  EXPECT_EQ(basis.tree_factors.size(), n - 1);
  for (const auto& loop : basis.loops) {
    const SE2 product = Compose(graph, loop);
    EXPECT_LT(product.t.norm(), 1e-5);
  }
}

// Rank over GF(2) of the loops' edge sets: the number of independent loops.
int LoopRank(const std::vector<std::vector<CycleStep>>& loops, size_t edges) {
  const size_t words = (edges + 63) / 64;
  std::vector<std::vector<uint64_t>> rows;
  for (const auto& loop : loops) {
    std::vector<uint64_t> row(words, 0);
    for (const CycleStep& step : loop) row[step.factor / 64] ^= uint64_t{1} << (step.factor % 64);
    rows.push_back(row);
  }
  int rank = 0;
  for (size_t bit = 0; bit < edges && rank < static_cast<int>(rows.size()); ++bit) {
    const uint64_t mask = uint64_t{1} << (bit % 64);
    size_t pivot = rank;
    while (pivot < rows.size() && !(rows[pivot][bit / 64] & mask)) ++pivot;
    if (pivot == rows.size()) continue;
    std::swap(rows[rank], rows[pivot]);
    for (size_t r = 0; r < rows.size(); ++r) {
      if (r == static_cast<size_t>(rank) || !(rows[r][bit / 64] & mask)) continue;
      for (size_t w = 0; w < words; ++w) rows[r][w] ^= rows[rank][w];
    }
    ++rank;
  }
  return rank;
}

// The short basis keeps the fundamental basis' forest and loop factors; its loops are no longer
// and still independent.
void ExpectShortBasisOf(const PoseGraph& graph, const CycleBasis& fundamental,
                        const CycleBasis& short_cycles) {
  EXPECT_EQ(short_cycles.tree_factors, fundamental.tree_factors);
  EXPECT_EQ(short_cycles.loop_factors, fundamental.loop_factors);
  ASSERT_EQ(short_cycles.loops.size(), fundamental.loops.size());
  for (size_t l = 0; l < fundamental.loops.size(); ++l) {
    EXPECT_LE(short_cycles.loops[l].size(), fundamental.loops[l].size()) << "loop " << l;
  }
  EXPECT_EQ(LoopRank(short_cycles.loops, graph.factors().size()),
            static_cast<int>(short_cycles.loops.size()));
  ExpectLoopsClose(graph, short_cycles);
}

// On a lattice the fundamental loops from a corner root run back towards the corner; the short
// basis is the lattice's faces: every loop has 4 steps (the minimum cycle basis).
TEST(CycleBasisTest, ShortBasisOfALatticeIsItsFaces) {
  const int side = 8;
  Builder b(side * side);
  for (int row = 0; row < side; ++row) {
    for (int col = 0; col < side; ++col) {
      if (col + 1 < side) b.Edge(row * side + col, row * side + col + 1);
      if (row + 1 < side) b.Edge(row * side + col, (row + 1) * side + col);
    }
  }
  CycleBasis fundamental, short_cycles;
  ASSERT_NO_FATAL_FAILURE(BuildBothBases(*b.graph(), &fundamental, &short_cycles));
  ASSERT_EQ(short_cycles.loops.size(), static_cast<size_t>((side - 1) * (side - 1)));
  ExpectShortBasisOf(*b.graph(), fundamental, short_cycles);
  size_t longest_fundamental = 0;
  for (const auto& loop : fundamental.loops)
    longest_fundamental = std::max(longest_fundamental, loop.size());
  EXPECT_GT(longest_fundamental, 4u);
  for (const auto& loop : short_cycles.loops) EXPECT_EQ(loop.size(), 4u);
}

TEST(CycleBasisTest, ShortBasisOfMultiEdgesAndComponents) {
  Builder b(7);
  b.Edges({{0, 1}, {0, 1}, {1, 0}, {1, 2}, {2, 0}, {3, 4}, {4, 5}, {5, 3}, {5, 4}});
  CycleBasis fundamental, short_cycles;
  ASSERT_NO_FATAL_FAILURE(BuildBothBases(*b.graph(), &fundamental, &short_cycles));
  EXPECT_EQ(short_cycles.loops.size(), 9u - 6u + 2u);
  ExpectShortBasisOf(*b.graph(), fundamental, short_cycles);
}

TEST(CycleBasisTest, ShortBasisOfASimulatedCityIsIndependentAndShorter) {
  const PoseGraph graph = NearlyExactManhattan(600);
  CycleBasis fundamental, short_cycles;
  ASSERT_NO_FATAL_FAILURE(BuildBothBases(graph, &fundamental, &short_cycles));
  ASSERT_GT(fundamental.loops.size(), 50u);
  EXPECT_EQ(LoopRank(short_cycles.loops, graph.factors().size()),
            static_cast<int>(short_cycles.loops.size()));
  size_t fundamental_steps = 0, short_steps = 0;
  for (size_t l = 0; l < fundamental.loops.size(); ++l) {
    fundamental_steps += fundamental.loops[l].size();
    short_steps += short_cycles.loops[l].size();
    EXPECT_LE(short_cycles.loops[l].size(), fundamental.loops[l].size());
    const SE2 product = Compose(graph, short_cycles.loops[l]);
    EXPECT_LT(product.t.norm(), 1e-5);
  }
  EXPECT_LT(10 * short_steps, 6 * fundamental_steps);  // measured 2074 vs 4016 steps
}

TEST(CycleBasisTest, BasisKindNames) {
  CycleBasisKind kind;
  ASSERT_TRUE(ParseCycleBasisKind("short", &kind).ok());
  EXPECT_EQ(kind, CycleBasisKind::kShortCycles);
  EXPECT_STREQ(CycleBasisKindName(kind), "short");
  ASSERT_TRUE(ParseCycleBasisKind("fundamental", &kind).ok());
  EXPECT_STREQ(CycleBasisKindName(kind), "fundamental");
  const Status status = ParseCycleBasisKind("minimum", &kind);
  testing::ExpectError(status, Status::Code::kInvalidArgument, "fundamental, short");
}

}  // namespace
}  // namespace cairn
