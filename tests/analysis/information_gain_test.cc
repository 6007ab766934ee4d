#include "cairn/analysis/information_gain.h"

#include <algorithm>
#include <cmath>
#include <random>
#include <sstream>

#include "builtin_test_util.h"
#include "cairn/analysis/tree_connectivity.h"
#include "cairn/analysis/weighted_laplacian.h"
#include "gtest/gtest.h"
#include "structure_test_util.h"

namespace cairn {
namespace {

// The low-rank update on the base factor equals refactorizing the graph with the edges added.
TEST(InformationGain, EqualsRefactorization) {
  std::mt19937 rng(21);
  const GraphStructure base = testing::RandomStructure(80, 20, &rng);
  InformationGainEvaluator evaluator;
  ASSERT_TRUE(evaluator.Init(base).ok());
  TreeConnectivity before;
  double t_before = 0.0;
  ASSERT_TRUE(ComputeTreeConnectivity(base, &before).ok());
  ASSERT_TRUE(ComputeTOptimality(base, &t_before).ok());
  std::uniform_int_distribution<int> vertex(0, 79);
  for (int trial = 0; trial < 10; ++trial) {
    std::vector<WeightedEdge> edges;
    for (int k = 0; k < 1 + trial % 4; ++k) {
      const int a = vertex(rng);
      int b = vertex(rng);
      while (b == a) b = vertex(rng);
      edges.push_back({a, b, 0.5 + trial, 2.0});
    }
    InformationGain gain;
    ASSERT_TRUE(evaluator.Evaluate(edges, &gain).ok());
    GraphStructure grown = base;
    grown.edges.insert(grown.edges.end(), edges.begin(), edges.end());
    TreeConnectivity after;
    double t_after = 0.0;
    ASSERT_TRUE(ComputeTreeConnectivity(grown, &after).ok());
    ASSERT_TRUE(ComputeTOptimality(grown, &t_after).ok());
    EXPECT_NEAR(gain.translation_tau_gain, after.translation - before.translation, 1e-8);
    EXPECT_NEAR(gain.rotation_tau_gain, after.rotation - before.rotation, 1e-8);
    EXPECT_NEAR(gain.d_opt_gain, 2 * gain.translation_tau_gain + gain.rotation_tau_gain, 1e-12);
    EXPECT_NEAR(gain.t_opt_gain, t_after - t_before, 1e-9);
  }
}

// Sets larger than max_lemma_edges are refactorized: the same gains as the lemma, on sets of
// 1 to 120 edges (both paths forced by the options).
TEST(InformationGain, RefactorizedSetsEqualTheLemma) {
  std::mt19937 rng(8);
  const GraphStructure base = testing::RandomStructure(150, 40, &rng);
  InformationGainOptions refactorize;
  refactorize.max_lemma_edges = 0;
  refactorize.lemma_within_factor_size = false;
  InformationGainOptions lemma;
  lemma.max_lemma_edges = 1000;
  InformationGainEvaluator by_lemma, by_factor;
  ASSERT_TRUE(by_lemma.Init(base, lemma).ok());
  ASSERT_TRUE(by_factor.Init(base, refactorize).ok());
  std::uniform_int_distribution<int> vertex(0, 149);
  for (int size : {1, 5, 65, 120}) {
    std::vector<WeightedEdge> edges;
    for (int k = 0; k < size; ++k) {
      const int a = vertex(rng);
      int b = vertex(rng);
      while (b == a) b = vertex(rng);
      edges.push_back({a, b, 0.3 + k % 7, 1.5});
    }
    InformationGain a, b;
    ASSERT_TRUE(by_lemma.Evaluate(edges, &a).ok());
    ASSERT_TRUE(by_factor.Evaluate(edges, &b).ok());
    EXPECT_NEAR(a.translation_tau_gain, b.translation_tau_gain,
                1e-9 * std::max(1.0, a.translation_tau_gain))
        << size << " edges";
    EXPECT_NEAR(a.rotation_tau_gain, b.rotation_tau_gain, 1e-9 * std::max(1.0, a.rotation_tau_gain))
        << size << " edges";
    EXPECT_EQ(a.t_opt_gain, b.t_opt_gain);
  }
}

// A set just above max_lemma_edges on a long chain: the lemma still measures it (|set|^2 is
// below the factor's size), so a weak set's gain is its own tiny value; refactorized, it is a
// difference of two log-determinants over 4000 pivots each, rounding noise clamped at zero.
TEST(InformationGain, WeakSetsAboveTheLemmaLimitKeepTheirGain) {
  const int n = 4000;
  std::vector<std::pair<int, int>> chain;
  for (int i = 0; i + 1 < n; ++i) chain.push_back({i, i + 1});
  const GraphStructure base = testing::MakeStructure(n, chain, 1.0, 1.0);
  std::vector<WeightedEdge> weak;
  for (int k = 0; k < 65; ++k) weak.push_back({10 * k + 1, 10 * k + 3, 1e-12, 1e-12});
  InformationGainOptions defaults, lemma, refactorize;
  lemma.max_lemma_edges = 1000;
  refactorize.lemma_within_factor_size = false;
  InformationGainEvaluator by_default, by_lemma, by_factor;
  ASSERT_TRUE(by_default.Init(base, defaults).ok());
  ASSERT_TRUE(by_lemma.Init(base, lemma).ok());
  ASSERT_TRUE(by_factor.Init(base, refactorize).ok());
  InformationGain a, b, c;
  ASSERT_TRUE(by_default.Evaluate(weak, &a).ok());
  ASSERT_TRUE(by_lemma.Evaluate(weak, &b).ok());
  ASSERT_TRUE(by_factor.Evaluate(weak, &c).ok());
  // Each edge adds about w * 2 (the effective resistance of two chain links) to log det.
  EXPECT_NEAR(b.translation_tau_gain, 65 * 2e-12, 1e-13);
  EXPECT_DOUBLE_EQ(a.translation_tau_gain, b.translation_tau_gain);
  EXPECT_DOUBLE_EQ(a.rotation_tau_gain, b.rotation_tau_gain);
  EXPECT_GE(c.translation_tau_gain, 0.0);
  EXPECT_GE(c.rotation_tau_gain, 0.0);
}

// A set whose factor would exceed max_factor_nonzeros is refused before it is factorized, the
// Status naming the count, the limit and the set (RankCandidateSets' prefix).
TEST(InformationGain, RefusesASetWhoseFactorIsTooBig) {
  std::mt19937 rng(4);
  const GraphStructure base = testing::RandomStructure(200, 10, &rng);
  std::vector<WeightedEdge> edges;
  std::uniform_int_distribution<int> vertex(0, 199);
  for (int k = 0; k < 400; ++k) {  // random long edges: a factor with much fill
    const int a = vertex(rng);
    int b = vertex(rng);
    while (b == a) b = vertex(rng);
    edges.push_back({a, b, 1.0, 1.0});
  }
  InformationGainOptions options;
  options.max_factor_nonzeros = 2000;
  InformationGainEvaluator evaluator;
  ASSERT_TRUE(evaluator.Init(base, options).ok());
  InformationGain gain;
  const Status status = evaluator.Evaluate(edges, &gain);
  testing::ExpectError(status, Status::Code::kInvalidArgument, "its 400 edges make the factor");
  EXPECT_NE(status.message().find("more than max_factor_nonzeros = 2e+03"), std::string::npos)
      << status.message();
  options.max_factor_nonzeros = 0.0;
  EXPECT_FALSE(evaluator.Init(base, options).ok());
}

TEST(InformationGain, RanksAndReadsCandidateFile) {
  PoseGraph graph(&testing::BuiltinRegistry());
  std::ostringstream text;
  for (int i = 0; i < 10; ++i) text << "VERTEX_SE2 " << i << " " << i << " 0 0\n";
  for (int i = 0; i + 1 < 10; ++i)
    text << "EDGE_SE2 " << i << " " << i + 1 << " 1 0 0 1 0 0 1 0 1\n";
  ASSERT_TRUE(testing::ReadsInto(text.str(), &graph));
  std::istringstream candidates(
      "# loop closures\n"
      "CANDIDATE short\n"
      "EDGE_SE2 3 4 1 0 0 1 0 0 1 0 1\n"
      "CANDIDATE long loop\n"
      "EDGE_SE2 0 9 9 0 0 1 0 0 1 0 1\n"
      "CANDIDATE two\n"
      "EDGE_SE2 0 5 5 0 0 1 0 0 1 0 1\n"
      "EDGE_SE2 5 9 4 0 0 1 0 0 1 0 1\n");
  std::vector<CandidateSet> sets;
  ASSERT_TRUE(ReadCandidateSetsFromStream(candidates, "c.g2o", graph, &sets).ok());
  ASSERT_EQ(sets.size(), 3u);
  EXPECT_EQ(sets[1].name, "long loop");
  std::vector<InformationGain> ranked;
  ASSERT_TRUE(RankCandidateSets(graph, sets, WeightRule::kGeometricMean, &ranked).ok());
  // Two closures beat the long loop, which beats a parallel edge on a short stretch.
  EXPECT_EQ(ranked[0].name, "two");
  EXPECT_EQ(ranked[1].name, "long loop");
  EXPECT_EQ(ranked[2].name, "short");
  // Long loop on a path: log((9 + 1) / 1) per part, since the cycle C_10 has 10 trees.
  EXPECT_NEAR(ranked[1].rotation_tau_gain, std::log(10.0), 1e-9);

  std::istringstream unnamed("EDGE_SE2 3 4 1 0 0 1 0 0 1 0 1\n\nEDGE_SE2 1 8 1 0 0 1 0 0 1 0 1\n");
  ASSERT_TRUE(ReadCandidateSetsFromStream(unnamed, "c.g2o", graph, &sets).ok());
  ASSERT_EQ(sets.size(), 2u);
  EXPECT_EQ(sets[1].name, "line 3");
}

TEST(InformationGain, BadCandidatesAreAClearStatus) {
  const PoseGraph graph = testing::GraphFromText(
      "VERTEX_SE2 0 0 0 0\nVERTEX_SE2 1 1 0 0\nEDGE_SE2 0 1 1 0 0 1 0 0 1 0 1\n");
  std::vector<CandidateSet> sets;
  std::istringstream missing("EDGE_SE2 0 7 1 0 0 1 0 0 1 0 1\n");
  Status status = ReadCandidateSetsFromStream(missing, "c.g2o", graph, &sets);
  EXPECT_NE(status.message().find("c.g2o:1: EDGE_SE2 refers to missing vertex 7"),
            std::string::npos)
      << status.message();
  std::istringstream zero("EDGE_SE2 0 1 1 0 0 0 0 0 0 0 0\n");
  EXPECT_FALSE(ReadCandidateSetsFromStream(zero, "c.g2o", graph, &sets).ok());
  std::istringstream unknown("# header\nEDGE_SE2 0 1 1 0 0 1 0 0 1 0 1\nEDGE_NOPE 0 1 2\n");
  status = ReadCandidateSetsFromStream(unknown, "c.g2o", graph, &sets);
  EXPECT_NE(status.message().find("c.g2o:3: EDGE_NOPE: unknown tag"), std::string::npos)
      << status.message();
  // A relative-pose tag of the other vertex kind, a prior and a self-loop: named by file:line,
  // not later by the ranking.
  std::istringstream other_kind(
      "EDGE_SE3:QUAT 0 1 1 0 0 0 0 0 1 1 0 0 0 0 0 1 0 0 0 0 1 0 0 0 1 0 0 1 0 1\n");
  status = ReadCandidateSetsFromStream(other_kind, "c.g2o", graph, &sets);
  EXPECT_NE(
      status.message().find("c.g2o:1: EDGE_SE3:QUAT needs an SE3 vertex, but vertex 0 is SE2"),
      std::string::npos)
      << status.message();
  std::istringstream prior("EDGE_PRIOR_SE2 0 0 0 0 1 0 0 1 0 1\n");
  status = ReadCandidateSetsFromStream(prior, "c.g2o", graph, &sets);
  EXPECT_NE(status.message().find("c.g2o:1: EDGE_PRIOR_SE2: not a binary factor"),
            std::string::npos)
      << status.message();
  std::istringstream loop("EDGE_SE2 1 1 0 0 0 1 0 0 1 0 1\n");
  status = ReadCandidateSetsFromStream(loop, "c.g2o", graph, &sets);
  EXPECT_NE(status.message().find("c.g2o:1: EDGE_SE2 is a self-loop on vertex 1"),
            std::string::npos)
      << status.message();
  std::istringstream empty_set("CANDIDATE a\n");
  EXPECT_FALSE(ReadCandidateSetsFromStream(empty_set, "c.g2o", graph, &sets).ok());
  EXPECT_EQ(ReadCandidateSets("/no/such/file.g2o", graph, &sets).code(), Status::Code::kIoError);
  GraphStructure s = testing::MakeStructure(3, {{0, 1}, {1, 2}});
  InformationGainEvaluator evaluator;
  ASSERT_TRUE(evaluator.Init(s).ok());
  InformationGain gain;
  EXPECT_FALSE(evaluator.Evaluate({{0, 2, std::nan(""), 1.0}}, &gain).ok());
  EXPECT_FALSE(evaluator.Evaluate({{0, 5, 1.0, 1.0}}, &gain).ok());
}

}  // namespace
}  // namespace cairn
