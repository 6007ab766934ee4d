#include "cairn/analysis/anchor_selection.h"

#include <algorithm>
#include <cmath>
#include <random>

#include "builtin_test_util.h"
#include "gtest/gtest.h"
#include "structure_test_util.h"

namespace cairn {
namespace {

AnchorOptions Options(int k, double wt = 3.0, double wr = 0.7) {
  AnchorOptions options;
  options.count = k;
  options.translation_weight = wt;
  options.rotation_weight = wr;
  return options;
}

// The updating greedy (selected inverse, Sherman-Morrison, rank-1 factor updates) picks what the
// greedy that refactorizes per candidate picks, with the same objective after each pick, and
// that objective equals a fresh factorization of L + a sum e e^T.
TEST(AnchorSelection, RankOneUpdatesEqualRefactorization) {
  std::mt19937 rng(11);
  for (int trial = 0; trial < 4; ++trial) {
    const GraphStructure s = testing::RandomStructure(40, 15, &rng);
    AnchorSelection greedy, naive;
    ASSERT_TRUE(SelectAnchors(s, Options(6), AnchorMethod::kGreedy, &greedy).ok());
    ASSERT_TRUE(SelectAnchors(s, Options(6), AnchorMethod::kGreedyRefactorize, &naive).ok());
    ASSERT_EQ(greedy.picks.size(), 6u);
    EXPECT_NEAR(greedy.initial_objective, naive.initial_objective, 1e-9);
    std::vector<int> chosen;
    for (size_t k = 0; k < 6; ++k) {
      EXPECT_EQ(greedy.picks[k].index, naive.picks[k].index) << "trial " << trial << " pick " << k;
      EXPECT_NEAR(greedy.picks[k].objective, naive.picks[k].objective, 1e-8);
      chosen.push_back(greedy.picks[k].index);
      double refactorized = 0.0;
      ASSERT_TRUE(AnchorObjective(s, Options(6), chosen, &refactorized).ok());
      EXPECT_NEAR(greedy.picks[k].objective, refactorized, 1e-8);
    }
    EXPECT_EQ(greedy.factorizations, 4);
    EXPECT_GT(naive.factorizations, 6 * 30);
  }
}

// Many picks on a long chain (a deep elimination tree, where the updates accumulate): every
// objective still equals a fresh factorization, and no vertex is picked twice.
TEST(AnchorSelection, ManyPicksOnAChainStayExact) {
  std::vector<std::pair<int, int>> chain;
  for (int i = 0; i + 1 < 150; ++i) chain.push_back({i, i + 1});
  GraphStructure s = testing::MakeStructure(150, chain);
  std::mt19937 rng(3);  // distinct weights: no exact ties for rounding to break differently
  std::uniform_real_distribution<double> weight(0.5, 2.0);
  for (WeightedEdge& e : s.edges) {
    e.translation = weight(rng);
    e.rotation = weight(rng);
  }
  AnchorSelection greedy, naive;
  ASSERT_TRUE(SelectAnchors(s, Options(25), AnchorMethod::kGreedy, &greedy).ok());
  ASSERT_TRUE(SelectAnchors(s, Options(25), AnchorMethod::kGreedyRefactorize, &naive).ok());
  std::vector<int> chosen;
  for (size_t k = 0; k < greedy.picks.size(); ++k) {
    EXPECT_EQ(std::count(chosen.begin(), chosen.end(), greedy.picks[k].index), 0);
    chosen.push_back(greedy.picks[k].index);
    EXPECT_NEAR(greedy.picks[k].objective, naive.picks[k].objective, 1e-7) << "pick " << k;
  }
  double refactorized = 0.0;
  ASSERT_TRUE(AnchorObjective(s, Options(25), chosen, &refactorized).ok());
  EXPECT_NEAR(greedy.picks.back().objective, refactorized, 1e-7);
}

// Against exhaustive search: greedy >= (1 - 1/e) of the best gain (and usually equal).
TEST(AnchorSelection, GreedyWithinTheGuaranteeOfExhaustive) {
  std::mt19937 rng(5);
  for (int trial = 0; trial < 5; ++trial) {
    const GraphStructure s = testing::RandomStructure(12, 6, &rng);
    for (int k : {1, 2, 3}) {
      AnchorSelection greedy, best;
      ASSERT_TRUE(SelectAnchors(s, Options(k), AnchorMethod::kGreedy, &greedy).ok());
      ASSERT_TRUE(SelectAnchors(s, Options(k), AnchorMethod::kExhaustive, &best).ok());
      const double f0 = best.initial_objective;
      const double greedy_gain = greedy.picks.back().objective - f0;
      const double best_gain = best.picks.back().objective - f0;
      EXPECT_LE(greedy_gain, best_gain + 1e-9);
      EXPECT_GE(greedy_gain, (1.0 - 1.0 / std::exp(1.0)) * best_gain - 1e-9);
      if (k == 1) {
        EXPECT_NEAR(greedy_gain, best_gain, 1e-9);  // greedy is exact for one pick
      }
    }
  }
}

// Monotone and submodular spot checks: for A a subset of B and i outside B,
// f(A + i) - f(A) >= f(B + i) - f(B) >= 0.
TEST(AnchorSelection, ObjectiveIsMonotoneSubmodular) {
  std::mt19937 rng(9);
  const GraphStructure s = testing::RandomStructure(25, 10, &rng);
  std::uniform_int_distribution<int> vertex(1, 24);  // vertex 0 is the removed gauge
  for (int trial = 0; trial < 30; ++trial) {
    std::vector<int> b;
    for (int k = 0; k < 5; ++k) b.push_back(vertex(rng));
    const std::vector<int> a(b.begin(), b.begin() + 2);
    int i = vertex(rng);
    while (std::find(b.begin(), b.end(), i) != b.end()) i = vertex(rng);
    double fa, fb, fai, fbi;
    std::vector<int> ai = a, bi = b;
    ai.push_back(i);
    bi.push_back(i);
    ASSERT_TRUE(AnchorObjective(s, Options(1), a, &fa).ok());
    ASSERT_TRUE(AnchorObjective(s, Options(1), b, &fb).ok());
    ASSERT_TRUE(AnchorObjective(s, Options(1), ai, &fai).ok());
    ASSERT_TRUE(AnchorObjective(s, Options(1), bi, &fbi).ok());
    EXPECT_GE(fbi - fb, -1e-12);
    EXPECT_GE(fai - fa, fbi - fb - 1e-9) << "trial " << trial;
  }
}

TEST(AnchorSelection, BadInputIsAClearStatus) {
  const GraphStructure s = testing::MakeStructure(5, testing::CycleGraph(5));
  AnchorSelection selection;
  Status status = SelectAnchors(s, Options(5), AnchorMethod::kGreedy, &selection);
  testing::ExpectError(status, Status::Code::kInvalidArgument,
                       "cannot choose 5 anchors: the graph has 5 vertices, 4 of them");
  EXPECT_FALSE(SelectAnchors(s, Options(0), AnchorMethod::kGreedy, &selection).ok());
  EXPECT_FALSE(SelectAnchors(s, Options(1, 0.0), AnchorMethod::kGreedy, &selection).ok());
  EXPECT_FALSE(
      SelectAnchors(s, Options(1, 1.0, std::nan("")), AnchorMethod::kGreedy, &selection).ok());
  GraphStructure zero = s;
  zero.edges[2].rotation = 0.0;
  status = SelectAnchors(zero, Options(1), AnchorMethod::kGreedy, &selection);
  EXPECT_NE(status.message().find("weights must be finite and positive"), std::string::npos)
      << status.message();
  GraphStructure disconnected = testing::MakeStructure(4, {{0, 1}, {2, 3}});
  EXPECT_EQ(SelectAnchors(disconnected, Options(1), AnchorMethod::kGreedy, &selection).code(),
            Status::Code::kFailedPrecondition);
  const GraphStructure big = testing::MakeStructure(60, testing::CycleGraph(60));
  status = SelectAnchors(big, Options(6), AnchorMethod::kExhaustive, &selection);
  EXPECT_NE(status.message().find("too large"), std::string::npos) << status.message();
}

// On a long cycle the first anchor goes opposite the gauge vertex (the least-constrained pose).
TEST(AnchorSelection, FirstAnchorOnACycleIsOppositeTheGauge) {
  const GraphStructure s = testing::MakeStructure(20, testing::CycleGraph(20));
  AnchorSelection selection;
  ASSERT_TRUE(SelectAnchors(s, Options(1), AnchorMethod::kGreedy, &selection).ok());
  EXPECT_EQ(selection.picks[0].id, 10);
}

TEST(AnchorSelection, AnchorsBecomePriorsTheGraphAccepts) {
  PoseGraph graph(&testing::BuiltinRegistry());
  ASSERT_TRUE(testing::ReadsInto(
      "VERTEX_SE3:QUAT 0 0 0 0 0 0 0 1\nVERTEX_SE3:QUAT 1 1 0 0 0 0 0 1\n", &graph));
  const double pose[7] = {1, 0, 0, 0, 0, 0, 1};
  Factor pose_prior, position_prior;
  ASSERT_TRUE(
      MakeAnchorPrior(graph, 1, AnchorPriorKind::kPose, pose, 100.0, 400.0, &pose_prior).ok());
  EXPECT_EQ(pose_prior.tag, "EDGE_SE3_PRIOR");
  EXPECT_DOUBLE_EQ(pose_prior.information(5, 5), 400.0);
  EXPECT_TRUE(graph.AddFactor(pose_prior).ok());
  ASSERT_TRUE(
      MakeAnchorPrior(graph, 1, AnchorPriorKind::kPosition, pose, 100.0, 400.0, &position_prior)
          .ok());
  EXPECT_EQ(position_prior.tag, "EDGE_SE3_XYZ_PRIOR");
  EXPECT_TRUE(graph.AddFactor(position_prior).ok());
  EXPECT_EQ(MakeAnchorPrior(graph, 9, AnchorPriorKind::kPose, pose, 1.0, 1.0, &pose_prior).code(),
            Status::Code::kNotFound);
}

}  // namespace
}  // namespace cairn
