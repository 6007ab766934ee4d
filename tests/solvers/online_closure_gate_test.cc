// The incremental optimizer's map questions (joint marginals, candidates' gate distances)
// against the batch covariances of the same graph, and OnlineClosureGate's verdicts: a planted
// replay, a deferred closure revived by a later one, support, the reject, re-check and deferral
// limits, ties between components, anchored components and priors, the unit variance,
// removed vertices, retraction, stopped updates, bad input.
#include "cairn/solvers/online_closure_gate.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "cairn/core/factor.h"
#include "cairn/solvers/chi_square.h"
#include "cairn/solvers/covariance.h"
#include "cairn/solvers/incremental_optimizer.h"
#include "cairn/solvers/optimizer.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "simulation_test_util.h"

namespace cairn {
namespace {

using testing::BuiltinRegistry;
using ::testing::HasSubstr;

bool IsClosure(const Factor& factor) {
  return IsBinaryFactor(factor) && ClassifyEdge(factor) == EdgeKind::kLoopClosure;
}

// The incremental map of `graph` without every `leave_out`-th loop closure (and without the
// planted outliers), updated to its optimum; the left-out closures in `left_out`.
void BuildMap(const testing::Planted& planted, size_t leave_out, IncrementalOptimizer* optimizer,
              std::vector<Factor>* left_out) {
  for (const Vertex& vertex : planted.without.vertices())
    ASSERT_TRUE(optimizer->AddVertex(vertex).ok());
  size_t closures = 0;
  for (const Factor& factor : planted.without.factors()) {
    if (IsClosure(factor) && closures++ % leave_out == 0) {
      left_out->push_back(factor);
    } else {
      ASSERT_TRUE(optimizer->AddFactor(factor).ok());
    }
  }
  UpdateBudget budget;
  budget.max_iterations = 100;
  UpdateSummary summary;
  ASSERT_TRUE(optimizer->Update(budget, &summary).ok());
  ASSERT_TRUE(summary.converged());
}

TEST(IncrementalMapQuestionsTest, JointMarginalsAndGateDistancesEqualTheBatchOnes) {
  for (World world : {World::kManhattan, World::kSphere}) {
    SCOPED_TRACE(WorldName(world));
    const testing::Planted planted = testing::PlantedGraph(world, 150, 0.2, 3);
    IncrementalOptions options;
    options.relinearize_threshold = 1e-9;  // at the optimum, as the batch computes there
    IncrementalOptimizer optimizer(&BuiltinRegistry(), options);
    std::vector<Factor> candidates;
    BuildMap(planted, 4, &optimizer, &candidates);
    ASSERT_GE(candidates.size(), 3u);
    for (size_t f : planted.outliers) candidates.push_back(planted.graph.factors()[f]);
    PoseGraph map(&BuiltinRegistry());
    ASSERT_TRUE(optimizer.ExportGraph(&map).ok());

    std::vector<double> batch;
    ASSERT_TRUE(ComputeFactorGateDistances(map, candidates, &batch).ok());
    double largest = 0.0;
    for (size_t c = 0; c < candidates.size(); ++c) {
      IncrementalOptimizer::GateResult gate;
      ASSERT_TRUE(optimizer.GateDistance({candidates[c]}, &gate).ok());
      EXPECT_NEAR(gate.distance, batch[c], 1e-6 * (1.0 + batch[c])) << "candidate " << c;
      EXPECT_GT(gate.leverage, 0.0);
      largest = std::max(largest, gate.distance);
    }
    EXPECT_GT(largest, 1e3);  // the planted outliers lie far from the map
    // Two candidates judged together: at least as far as each alone, and (to first order) the
    // chi2 the pair adds when it joins the map and is solved again.
    IncrementalOptimizer::GateResult pair, first, second;
    ASSERT_TRUE(optimizer.GateDistance({candidates[0], candidates[1]}, &pair).ok());
    ASSERT_TRUE(optimizer.GateDistance({candidates[0]}, &first).ok());
    ASSERT_TRUE(optimizer.GateDistance({candidates[1]}, &second).ok());
    EXPECT_GE(pair.distance, std::max(first.distance, second.distance) - 1e-9);
    EXPECT_GE(pair.leverage, std::max(first.leverage, second.leverage) - 1e-9);
    double before = 0.0;
    ASSERT_TRUE(optimizer.Chi2(&before).ok());
    PoseGraph with_pair = map;
    ASSERT_TRUE(with_pair.AddFactor(candidates[0]).ok());
    ASSERT_TRUE(with_pair.AddFactor(candidates[1]).ok());
    OptimizerSummary after;
    ASSERT_TRUE(Optimize(&with_pair, OptimizerOptions::FromEstimates(), &after).ok());
    const double added = after.final_chi2 - before;
    EXPECT_NEAR(pair.distance, added, 0.02 * added + 1e-6);

    const VertexId a = planted.without.vertices()[20].id;
    const VertexId b = planted.without.vertices()[130].id;
    std::vector<JointCovariance> joint;
    ASSERT_TRUE(ComputeJointCovariances(map, {{a, b}}, &joint).ok());
    Eigen::MatrixXd covariance;
    ASSERT_TRUE(optimizer.MarginalCovariance(std::vector<VertexId>{a, b}, &covariance).ok());
    ASSERT_EQ(covariance.rows(), joint[0].covariance.rows());
    EXPECT_LT((covariance - joint[0].covariance).norm(), 1e-6 * joint[0].covariance.norm())
        << covariance << "\n\n"
        << joint[0].covariance;
  }
}

TEST(IncrementalMapQuestionsTest, BadQuestionsAreRefused) {
  const testing::Planted planted = testing::PlantedGraph(World::kManhattan, 60, 0.0, 1);
  IncrementalOptimizer optimizer(&BuiltinRegistry());
  std::vector<Factor> candidates;
  BuildMap(planted, 2, &optimizer, &candidates);
  ASSERT_FALSE(candidates.empty());
  IncrementalOptimizer::GateResult gate;
  Factor unknown = candidates[0];
  unknown.vertices[1] = 999999;
  EXPECT_EQ(optimizer.GateDistance({unknown}, &gate).code(), Status::Code::kInvalidArgument);
  Factor nan = candidates[0];
  nan.measurement[0] = std::nan("");
  EXPECT_EQ(optimizer.GateDistance({candidates[0], nan}, &gate).code(),
            Status::Code::kInvalidArgument);
  EXPECT_EQ(optimizer.GateDistance({}, &gate).code(), Status::Code::kInvalidArgument);
  EXPECT_EQ(optimizer.GateDistance({candidates[0]}, nullptr).code(),
            Status::Code::kInvalidArgument);
  Eigen::MatrixXd covariance;
  const VertexId v = planted.without.vertices()[3].id;
  EXPECT_THAT(optimizer.MarginalCovariance(std::vector<VertexId>{v, v}, &covariance).message(),
              HasSubstr("listed twice"));
  EXPECT_EQ(optimizer.MarginalCovariance(std::vector<VertexId>{}, &covariance).code(),
            Status::Code::kInvalidArgument);
  EXPECT_EQ(optimizer.MarginalCovariance(std::vector<VertexId>{v, 987654}, &covariance).code(),
            Status::Code::kNotFound);
  // Pending changes: nothing to answer from until the next Update.
  ASSERT_TRUE(optimizer.AddFactor(candidates[0]).ok());
  EXPECT_EQ(optimizer.GateDistance({candidates[0]}, &gate).code(),
            Status::Code::kFailedPrecondition);
  EXPECT_EQ(optimizer.MarginalCovariance(std::vector<VertexId>{v}, &covariance).code(),
            Status::Code::kFailedPrecondition);
}

// A planted replay: odometry trusted, every loop closure (true and planted) offered on arrival.
TEST(OnlineClosureGateTest, APlantedReplayKeepsTheTrueClosures) {
  for (World world : {World::kManhattan, World::kSphere}) {
    SCOPED_TRACE(WorldName(world));
    const testing::Planted planted = testing::PlantedGraph(world, 400, 0.5, 2);
    IncrementalOptimizer optimizer(&BuiltinRegistry());
    OnlineClosureGate gate(&optimizer);
    // Each factor arrives with its highest vertex.
    const PoseGraph& graph = planted.graph;
    std::vector<std::vector<size_t>> arriving(graph.vertices().size());
    for (size_t f = 0; f < graph.factors().size(); ++f) {
      int highest = 0;
      for (VertexId id : graph.factors()[f].vertices)
        highest = std::max(highest, graph.VertexIndex(id));
      arriving[highest].push_back(f);
    }
    std::vector<int64_t> ticket_of(graph.factors().size(), -1);
    int revived = 0;
    for (size_t v = 0; v < graph.vertices().size(); ++v) {
      ASSERT_TRUE(optimizer.AddVertex(graph.vertices()[v]).ok());
      for (size_t f : arriving[v]) {
        if (IsClosure(graph.factors()[f])) {
          ASSERT_TRUE(gate.Offer(graph.factors()[f], &ticket_of[f]).ok());
        } else {
          ASSERT_TRUE(optimizer.AddFactor(graph.factors()[f]).ok());
        }
      }
      ClosureGateSummary summary;
      ASSERT_TRUE(gate.Update(UpdateBudget{}, &summary).ok()) << "step " << v;
      revived += summary.revived;
    }
    int true_closures = 0, kept_true = 0, kept_wrong = 0, undecided = 0;
    for (size_t f = 0; f < graph.factors().size(); ++f) {
      if (ticket_of[f] < 0) continue;
      const OfferedClosure& closure = gate.closures()[ticket_of[f]];
      const bool wrong =
          std::find(planted.outliers.begin(), planted.outliers.end(), f) != planted.outliers.end();
      const bool kept = closure.verdict == ClosureVerdict::kAccepted;
      if (!wrong) ++true_closures;
      if (kept) ++(wrong ? kept_wrong : kept_true);
      if (closure.verdict == ClosureVerdict::kPending) ++undecided;
    }
    EXPECT_EQ(undecided, 0);
    ASSERT_GE(planted.outliers.size(), 10u);
    EXPECT_EQ(kept_wrong, 0);
    EXPECT_GE(kept_true, 0.95 * true_closures) << kept_true << " of " << true_closures;
    // The map is the optimum of what was accepted.
    PoseGraph map(&BuiltinRegistry());
    ASSERT_TRUE(optimizer.ExportGraph(&map).ok());
    double chi2 = 0.0;
    ASSERT_TRUE(optimizer.Chi2(&chi2).ok());
    OptimizerSummary batch;
    ASSERT_TRUE(Optimize(&map, OptimizerOptions::FromEstimates(), &batch).ok());
    EXPECT_LT(std::abs(chi2 - batch.final_chi2), 1e-5 * batch.final_chi2);
  }
}

Factor Relative(VertexId a, VertexId b, double x, double sigma) {
  return MakeFactor("EDGE_SE2", {a, b}, {x, 0.0, 0.0},
                    Eigen::Matrix3d::Identity() / (sigma * sigma));
}

// Poses `first` at (x, 0, 0) and first + 1 at (x + 1, 0, 0), odometry between them measuring
// (1, 0, 0) with sigma 0.1.
void AddPair(IncrementalOptimizer* optimizer, VertexId first, double x) {
  const double at[3] = {x, 0.0, 0.0};
  const double next[3] = {x + 1.0, 0.0, 0.0};
  ASSERT_TRUE(optimizer->AddVertex(first, "VERTEX_SE2", at).ok());
  ASSERT_TRUE(optimizer->AddVertex(first + 1, "VERTEX_SE2", next).ok());
  ASSERT_TRUE(optimizer->AddFactor(Relative(first, first + 1, 1.0, 0.1)).ok());
}

// Two poses, odometry 0 -> 1 (vertex 0 holds the gauge).
void TwoPoses(IncrementalOptimizer* optimizer) { AddPair(optimizer, 0, 0.0); }

// Closures 0 -> 1 with sigma 0.1 (leverage 1: the map's variance 0.01 over theirs) measuring
// 1 + delta: distance delta^2 / 0.02 along x. A (delta 0.8, distance 32 > q = 21.1) is
// deferred; B (delta 0.6, 18) is accepted and moves the map half-way (x 1.3, variance 0.005):
// A's distance becomes 0.5^2 / 0.015 = 16.7 with leverage 0.5, and A is revived.
TEST(OnlineClosureGateTest, ALaterClosureRevivesADeferredOne) {
  IncrementalOptimizer optimizer(&BuiltinRegistry());
  TwoPoses(&optimizer);
  OnlineClosureGate gate(&optimizer);
  int64_t a = -1, b = -1;
  ASSERT_TRUE(gate.Offer(Relative(0, 1, 1.8, 0.1), &a).ok());
  ClosureGateSummary summary;
  ASSERT_TRUE(gate.Update(UpdateBudget{}, &summary).ok());
  EXPECT_EQ(gate.closures()[a].verdict, ClosureVerdict::kDeferred);
  EXPECT_NEAR(gate.closures()[a].distance, 32.0, 1e-6);
  EXPECT_NEAR(gate.closures()[a].leverage, 1.0, 1e-6);
  EXPECT_NEAR(gate.closures()[a].threshold, ChiSquareQuantile(3, 0.9999), 1e-9);
  EXPECT_EQ(summary.deferred, 1);
  EXPECT_EQ(summary.accepted, 0);
  EXPECT_EQ(optimizer.factor_count(), 1);

  ASSERT_TRUE(gate.Offer(Relative(0, 1, 1.6, 0.1), &b).ok());
  ASSERT_TRUE(gate.Update(UpdateBudget{}, &summary).ok());
  EXPECT_EQ(gate.closures()[b].verdict, ClosureVerdict::kAccepted);
  EXPECT_NEAR(gate.closures()[b].distance, 18.0, 1e-6);
  EXPECT_FALSE(gate.closures()[b].revived);
  EXPECT_EQ(gate.closures()[a].verdict, ClosureVerdict::kAccepted);
  EXPECT_TRUE(gate.closures()[a].revived);
  EXPECT_NEAR(gate.closures()[a].distance, 0.25 / 0.015, 1e-6);
  EXPECT_NEAR(gate.closures()[a].leverage, 0.5, 1e-6);
  EXPECT_EQ(gate.closures()[a].judgements, 2);
  EXPECT_EQ(summary.accepted, 2);
  EXPECT_EQ(summary.revived, 1);
  EXPECT_EQ(summary.deferred, 0);
  EXPECT_EQ(summary.optimizer_updates, 3);
  EXPECT_EQ(optimizer.factor_count(), 3);
  EXPECT_GE(gate.closures()[a].key, 0);
  // The map is the mean of the three measurements of x.
  double pose[3];
  ASSERT_TRUE(optimizer.Estimate(1, pose).ok());
  EXPECT_NEAR(pose[0], (1.0 + 1.8 + 1.6) / 3.0, 1e-6);
}

TEST(OnlineClosureGateTest, FarClosuresAreRejectedAndDeferredOnesExpire) {
  IncrementalOptimizer optimizer(&BuiltinRegistry());
  TwoPoses(&optimizer);
  ClosureGateOptions options;
  options.max_rechecks = 2;
  OnlineClosureGate gate(&optimizer, options);
  int64_t far = -1, stale = -1;
  ASSERT_TRUE(gate.Offer(Relative(0, 1, 6.0, 0.1), &far).ok());    // distance 1250
  ASSERT_TRUE(gate.Offer(Relative(0, 1, 1.8, 0.1), &stale).ok());  // 32
  ClosureGateSummary summary;
  ASSERT_TRUE(gate.Update(UpdateBudget{}, &summary).ok());
  EXPECT_EQ(gate.closures()[far].verdict, ClosureVerdict::kRejected);
  EXPECT_GT(gate.closures()[far].distance, 10.0 * gate.closures()[far].threshold);
  EXPECT_EQ(gate.closures()[stale].verdict, ClosureVerdict::kDeferred);
  EXPECT_EQ(summary.rejected, 1);
  // Closures that agree with the map (and pull it nowhere) are accepted; each acceptance judges
  // the deferred one again, and its second re-judgement that fails rejects it.
  for (int step = 0; step < 2; ++step) {
    ASSERT_TRUE(gate.Offer(Relative(0, 1, 1.0, 10.0)).ok());
    ASSERT_TRUE(gate.Update(UpdateBudget{}, &summary).ok());
    EXPECT_EQ(summary.accepted, 1);
  }
  EXPECT_EQ(gate.closures()[stale].judgements, 3);
  EXPECT_EQ(gate.closures()[stale].verdict, ClosureVerdict::kRejected);
  EXPECT_EQ(summary.deferred, 0);
  EXPECT_EQ(optimizer.factor_count(), 3);  // the odometry and the two agreeing closures
}

// A straight corridor of 21 poses 1 m apart with loose odometry (sigma 0.3): the map is
// uncertain between its ends, so a closure 0 -> 20 that fits it proves little (leverage >> 1)
// and waits for support.
void Corridor(IncrementalOptimizer* optimizer) {
  for (VertexId id = 0; id <= 20; ++id) {
    const double pose[3] = {static_cast<double>(id), 0.0, 0.0};
    ASSERT_TRUE(optimizer->AddVertex(id, "VERTEX_SE2", pose).ok());
    if (id > 0) {
      ASSERT_TRUE(optimizer->AddFactor(Relative(id - 1, id, 1.0, 0.3)).ok());
    }
  }
}

TEST(OnlineClosureGateTest, UncertainClosuresNeedTheSupportOfAConsistentOne) {
  IncrementalOptimizer optimizer(&BuiltinRegistry());
  Corridor(&optimizer);
  OnlineClosureGate gate(&optimizer);
  // The corridor is really 20.5 m long: two closures that say so agree with each other.
  int64_t first = -1, second = -1, wrong = -1;
  ASSERT_TRUE(gate.Offer(Relative(0, 20, 20.5, 0.05), &first).ok());
  ClosureGateSummary summary;
  ASSERT_TRUE(gate.Update(UpdateBudget{}, &summary).ok());
  EXPECT_EQ(gate.closures()[first].verdict, ClosureVerdict::kDeferred);
  EXPECT_LE(gate.closures()[first].distance, gate.closures()[first].threshold);
  EXPECT_GT(gate.closures()[first].leverage, 100.0);
  // A wrong one nearby that also fits the uncertain map alone, but not with the first.
  ASSERT_TRUE(gate.Offer(Relative(1, 20, 17.5, 0.05), &wrong).ok());
  ASSERT_TRUE(gate.Update(UpdateBudget{}, &summary).ok());
  EXPECT_LE(gate.closures()[wrong].distance, gate.closures()[wrong].threshold);
  EXPECT_EQ(gate.closures()[wrong].verdict, ClosureVerdict::kDeferred);
  EXPECT_EQ(gate.closures()[first].verdict, ClosureVerdict::kDeferred);
  EXPECT_EQ(summary.pairs, 1);
  EXPECT_EQ(summary.accepted, 0);
  // The consistent second closure: accepted with the first, and the map then rejects the
  // wrong one (its re-judgement at the corrected map lies far beyond the gate).
  ASSERT_TRUE(gate.Offer(Relative(1, 20, 19.5, 0.05), &second).ok());
  ASSERT_TRUE(gate.Update(UpdateBudget{}, &summary).ok());
  EXPECT_EQ(gate.closures()[second].verdict, ClosureVerdict::kAccepted);
  EXPECT_TRUE(gate.closures()[second].supported);
  EXPECT_EQ(gate.closures()[first].verdict, ClosureVerdict::kAccepted);
  EXPECT_TRUE(gate.closures()[first].supported);
  EXPECT_EQ(gate.closures()[wrong].verdict, ClosureVerdict::kRejected);
  EXPECT_EQ(summary.supported, 2);
  double pose[3];
  ASSERT_TRUE(optimizer.Estimate(20, pose).ok());
  EXPECT_NEAR(pose[0], 20.5, 0.01);
}

TEST(OnlineClosureGateTest, BadInputIsRefusedAndChangesNothing) {
  IncrementalOptimizer optimizer(&BuiltinRegistry());
  TwoPoses(&optimizer);
  OnlineClosureGate gate(&optimizer);
  EXPECT_EQ(gate.Offer(Relative(0, 7, 1.0, 0.1)).code(), Status::Code::kInvalidArgument);
  Factor singular = Relative(0, 1, 1.0, 0.1);
  singular.information(1, 1) = 0.0;
  EXPECT_EQ(gate.Offer(singular).code(), Status::Code::kInvalidArgument);
  Factor nan = Relative(0, 1, 1.0, 0.1);
  nan.measurement[2] = std::nan("");
  EXPECT_EQ(gate.Offer(nan).code(), Status::Code::kInvalidArgument);
  EXPECT_TRUE(gate.closures().empty());

  ClosureGateOptions bad;
  bad.accept_probability = 1.0;
  EXPECT_EQ(OnlineClosureGate(&optimizer, bad).Update().code(), Status::Code::kInvalidArgument);
  bad.accept_probability = std::nan("");
  EXPECT_EQ(OnlineClosureGate(&optimizer, bad).Offer(Relative(0, 1, 1.0, 0.1)).code(),
            Status::Code::kInvalidArgument);
  bad = ClosureGateOptions();
  bad.reject_scale = std::numeric_limits<double>::infinity();
  EXPECT_FALSE(bad.Validate().ok());
  bad = ClosureGateOptions();
  bad.max_leverage = -1.0;
  EXPECT_FALSE(bad.Validate().ok());
  bad = ClosureGateOptions();
  bad.max_deferred = -1;
  EXPECT_FALSE(bad.Validate().ok());
  bad = ClosureGateOptions();
  bad.reject_scale = 0.5;
  EXPECT_FALSE(bad.Validate().ok());
  bad = ClosureGateOptions();
  bad.max_rechecks = 0;
  EXPECT_FALSE(bad.Validate().ok());
  bad = ClosureGateOptions();
  bad.max_leverage = std::nan("");
  EXPECT_FALSE(bad.Validate().ok());
  bad = ClosureGateOptions();
  bad.support_window = -1;
  EXPECT_FALSE(bad.Validate().ok());
  EXPECT_EQ(OnlineClosureGate(nullptr).Offer(Relative(0, 1, 1.0, 0.1)).code(),
            Status::Code::kInvalidArgument);

  // A vertex removed after its closure was offered: the closure is rejected, not added.
  const double two[3] = {2.0, 0.0, 0.0};
  ASSERT_TRUE(optimizer.AddVertex(2, "VERTEX_SE2", two).ok());
  int64_t orphan = -1;
  ASSERT_TRUE(gate.Offer(Relative(0, 2, 2.0, 0.1), &orphan).ok());
  ASSERT_TRUE(optimizer.RemoveVertex(2).ok());
  ASSERT_TRUE(gate.Update().ok());
  EXPECT_EQ(gate.closures()[orphan].verdict, ClosureVerdict::kRejected);
  EXPECT_EQ(optimizer.factor_count(), 1);
}

// A closure to a vertex the map does not yet relate (its only tie) cannot be judged: accepted.
TEST(OnlineClosureGateTest, AClosureNothingElseJudgesIsAccepted) {
  IncrementalOptimizer optimizer(&BuiltinRegistry());
  TwoPoses(&optimizer);
  const double far[3] = {50.0, 0.0, 0.0};
  ASSERT_TRUE(optimizer.AddVertex(2, "VERTEX_SE2", far).ok());
  OnlineClosureGate gate(&optimizer);
  int64_t tie = -1;
  ASSERT_TRUE(gate.Offer(Relative(1, 2, 1.0, 0.1), &tie).ok());
  ASSERT_TRUE(gate.Update().ok());
  EXPECT_EQ(gate.closures()[tie].verdict, ClosureVerdict::kAccepted);
  EXPECT_EQ(gate.closures()[tie].distance, 0.0);
  EXPECT_TRUE(std::isinf(gate.closures()[tie].leverage));
  double pose[3];
  ASSERT_TRUE(optimizer.Estimate(2, pose).ok());
  EXPECT_NEAR(pose[0], 2.0, 1e-6);
}

// Two corridors, each held by a FIX'd first pose: the map knows their relative pose (both are
// anchored), so a closure between them is judged like any other; without the FIX'd vertices it
// is the only tie and cannot be.
TEST(OnlineClosureGateTest, AnchoredComponentsAreJudgedTogether) {
  for (bool anchored : {true, false}) {
    SCOPED_TRACE(anchored ? "anchored" : "gauge-held");
    IncrementalOptimizer optimizer(&BuiltinRegistry());
    for (VertexId id = 0; id < 10; ++id) {
      const double pose[3] = {static_cast<double>(id % 5), id < 5 ? 0.0 : 10.0, 0.0};
      ASSERT_TRUE(optimizer.AddVertex(id, "VERTEX_SE2", pose, anchored && id % 5 == 0).ok());
      if (id % 5 != 0) {
        ASSERT_TRUE(optimizer.AddFactor(Relative(id - 1, id, 1.0, 0.1)).ok());
      }
    }
    OnlineClosureGate gate(&optimizer);
    // Pose 9 lies 10 m from pose 4 (y 10, x the same); this closure says 60 m along x.
    int64_t wrong = -1;
    ASSERT_TRUE(gate.Offer(Relative(4, 9, 60.0, 0.1), &wrong).ok());
    ASSERT_TRUE(gate.Update().ok());
    if (anchored) {
      EXPECT_EQ(gate.closures()[wrong].verdict, ClosureVerdict::kRejected);
      EXPECT_TRUE(std::isfinite(gate.closures()[wrong].leverage));
    } else {
      EXPECT_EQ(gate.closures()[wrong].verdict, ClosureVerdict::kAccepted);
      EXPECT_TRUE(std::isinf(gate.closures()[wrong].leverage));
    }
  }
}

// TwoPoses, and a second pair 10 -> 11 at x 20 that nothing relates to them (two components).
void TwoPairs(IncrementalOptimizer* optimizer) {
  TwoPoses(optimizer);
  AddPair(optimizer, 10, 20.0);
}

// Two ties between the same components in one step disagree: only the first is accepted at
// once; the second is judged again with the first in the map, and rejected.
TEST(OnlineClosureGateTest, OneTieARoundTheOthersJudgedAfterIt) {
  IncrementalOptimizer optimizer(&BuiltinRegistry());
  TwoPairs(&optimizer);
  OnlineClosureGate gate(&optimizer);
  int64_t first = -1, second = -1;
  ASSERT_TRUE(gate.Offer(Relative(1, 11, 5.0, 0.1), &first).ok());
  ASSERT_TRUE(gate.Offer(Relative(1, 11, -5.0, 0.1), &second).ok());
  ClosureGateSummary summary;
  ASSERT_TRUE(gate.Update(UpdateBudget{}, &summary).ok());
  EXPECT_EQ(gate.closures()[first].verdict, ClosureVerdict::kAccepted);
  EXPECT_EQ(gate.closures()[second].verdict, ClosureVerdict::kRejected);
  EXPECT_EQ(gate.closures()[second].judgements, 2);
  EXPECT_EQ(summary.accepted, 1);
}

// Ties cannot support each other: a third closure agreeing with the deferred second one does not
// pair with it; both are judged once the first is in the map, and rejected.
TEST(OnlineClosureGateTest, TiesDoNotSupportEachOther) {
  IncrementalOptimizer optimizer(&BuiltinRegistry());
  TwoPairs(&optimizer);
  OnlineClosureGate gate(&optimizer);
  int64_t first = -1, second = -1, third = -1;
  ASSERT_TRUE(gate.Offer(Relative(1, 11, 5.0, 0.1), &first).ok());
  ASSERT_TRUE(gate.Offer(Relative(1, 11, -5.0, 0.1), &second).ok());
  ASSERT_TRUE(gate.Offer(Relative(0, 11, -4.0, 0.1), &third).ok());  // agrees with the second
  ClosureGateSummary summary;
  ASSERT_TRUE(gate.Update(UpdateBudget{}, &summary).ok());
  EXPECT_EQ(gate.closures()[first].verdict, ClosureVerdict::kAccepted);
  EXPECT_EQ(gate.closures()[second].verdict, ClosureVerdict::kRejected);
  EXPECT_EQ(gate.closures()[third].verdict, ClosureVerdict::kRejected);
  EXPECT_EQ(summary.accepted, 1);
  EXPECT_EQ(summary.supported, 0);
}

// A tie near an accepted closure is still one tie a round.
TEST(OnlineClosureGateTest, ANearbyAcceptedClosureDoesNotAdmitASecondTie) {
  IncrementalOptimizer optimizer(&BuiltinRegistry());
  TwoPoses(&optimizer);
  OnlineClosureGate gate(&optimizer);
  int64_t agreeing = -1, first = -1, second = -1;
  ASSERT_TRUE(gate.Offer(Relative(0, 1, 1.0, 10.0), &agreeing).ok());
  ASSERT_TRUE(gate.Update().ok());
  ASSERT_EQ(gate.closures()[agreeing].verdict, ClosureVerdict::kAccepted);
  const double lone[3] = {2.0, 0.0, 0.0};
  ASSERT_TRUE(optimizer.AddVertex(2, "VERTEX_SE2", lone).ok());
  ASSERT_TRUE(gate.Offer(Relative(1, 2, 1.0, 0.1), &first).ok());
  ASSERT_TRUE(gate.Offer(Relative(1, 2, 5.0, 0.1), &second).ok());
  ASSERT_TRUE(gate.Update().ok());
  EXPECT_EQ(gate.closures()[first].verdict, ClosureVerdict::kAccepted);
  EXPECT_EQ(gate.closures()[second].verdict, ClosureVerdict::kRejected);
}

// A lone FIX'd vertex is known exactly: a closure onto it from an anchored chain is judged.
TEST(OnlineClosureGateTest, ALoneFixedVertexIsJudged) {
  IncrementalOptimizer optimizer(&BuiltinRegistry());
  for (VertexId id = 0; id < 5; ++id) {
    const double pose[3] = {static_cast<double>(id), 0.0, 0.0};
    ASSERT_TRUE(optimizer.AddVertex(id, "VERTEX_SE2", pose, id == 0).ok());
    if (id > 0) {
      ASSERT_TRUE(optimizer.AddFactor(Relative(id - 1, id, 1.0, 0.1)).ok());
    }
  }
  const double far[3] = {100.0, 0.0, 0.0};
  ASSERT_TRUE(optimizer.AddVertex(50, "VERTEX_SE2", far, /*fixed=*/true).ok());
  OnlineClosureGate gate(&optimizer);
  int64_t wrong = -1;
  ASSERT_TRUE(gate.Offer(Relative(4, 50, 60.0, 0.1), &wrong).ok());  // it lies 96 m on
  ASSERT_TRUE(gate.Update().ok());
  EXPECT_EQ(gate.closures()[wrong].verdict, ClosureVerdict::kRejected);
  EXPECT_TRUE(std::isfinite(gate.closures()[wrong].leverage));
}

// A prior on a component held only by its gauge measures where the gauge put it: unjudgeable;
// on a FIX'd component it is judged.
TEST(OnlineClosureGateTest, PriorsAreJudgedOnlyWhereTheMapIsAnchored) {
  const Factor prior =
      MakeFactor("EDGE_PRIOR_SE2", {1}, {30.0, 0.0, 0.0}, Eigen::Matrix3d::Identity() / 0.01);
  for (bool fixed : {false, true}) {
    IncrementalOptimizer optimizer(&BuiltinRegistry());
    const double origin[3] = {0.0, 0.0, 0.0};
    const double one[3] = {1.0, 0.0, 0.0};
    ASSERT_TRUE(optimizer.AddVertex(0, "VERTEX_SE2", origin, fixed).ok());
    ASSERT_TRUE(optimizer.AddVertex(1, "VERTEX_SE2", one).ok());
    ASSERT_TRUE(optimizer.AddFactor(Relative(0, 1, 1.0, 0.1)).ok());
    ASSERT_TRUE(optimizer.Update().ok());
    IncrementalOptimizer::GateResult gate;
    ASSERT_TRUE(optimizer.GateDistance({prior}, &gate).ok());
    if (fixed) {
      EXPECT_GT(gate.distance, 1e4);  // 29 m at sigma 0.1 (and 0.1 from the map)
      EXPECT_TRUE(std::isfinite(gate.leverage));
    } else {
      EXPECT_EQ(gate.distance, 0.0);
      EXPECT_TRUE(std::isinf(gate.leverage));
    }
  }
}

// The distances are taken over the map's variance of unit weight: a chain whose doubled
// odometry agrees to 1 cm at a claimed sigma of 1 m (the information 10^4 times pessimistic)
// rejects a closure 3 m off that the claimed sigma alone would accept.
TEST(OnlineClosureGateTest, PessimisticInformationIsScaledByTheUnitVariance) {
  for (bool use : {false, true}) {
    SCOPED_TRACE(use ? "scaled" : "as claimed");
    IncrementalOptimizer optimizer(&BuiltinRegistry());
    for (VertexId id = 0; id < 30; ++id) {
      const double pose[3] = {static_cast<double>(id), 0.0, 0.0};
      ASSERT_TRUE(optimizer.AddVertex(id, "VERTEX_SE2", pose).ok());
      if (id > 0) {
        ASSERT_TRUE(optimizer.AddFactor(Relative(id - 1, id, 1.005, 1.0)).ok());
        ASSERT_TRUE(optimizer.AddFactor(Relative(id - 1, id, 0.995, 1.0)).ok());
      }
    }
    ClosureGateOptions options;
    options.use_unit_variance = use;
    options.max_leverage = 1e9;  // the closure is judged by its distance alone
    OnlineClosureGate gate(&optimizer, options);
    int64_t off = -1;
    ASSERT_TRUE(gate.Offer(Relative(0, 29, 32.0, 1.0), &off).ok());
    ClosureGateSummary summary;
    ASSERT_TRUE(gate.Update(UpdateBudget{}, &summary).ok());
    double variance = 0.0, redundancy = 0.0;
    ASSERT_TRUE(optimizer.VarianceOfUnitWeight(&variance, &redundancy).ok());
    if (use) {
      // 29 links x 2 factors x 3 residuals, minus 29 free poses x 3: 87; each link's two
      // factors 0.01 apart: chi2 2 x 0.005^2 per link.
      EXPECT_DOUBLE_EQ(redundancy, 87.0);
      EXPECT_NEAR(summary.unit_variance, 29 * 2 * 0.005 * 0.005 / 87.0, 1e-9);
      EXPECT_NE(gate.closures()[off].verdict, ClosureVerdict::kAccepted);
    } else {
      EXPECT_EQ(summary.unit_variance, 1.0);
      EXPECT_EQ(gate.closures()[off].verdict, ClosureVerdict::kAccepted);
    }
  }
}

TEST(OnlineClosureGateTest, TheOldestDeferredIsRejectedBeyondTheLimit) {
  IncrementalOptimizer optimizer(&BuiltinRegistry());
  TwoPoses(&optimizer);
  ClosureGateOptions options;
  options.max_deferred = 1;
  OnlineClosureGate gate(&optimizer, options);
  int64_t older = -1, newer = -1;
  ASSERT_TRUE(gate.Offer(Relative(0, 1, 1.8, 0.1), &older).ok());  // distance 32: deferred
  ASSERT_TRUE(gate.Update().ok());
  ASSERT_TRUE(gate.Offer(Relative(0, 1, 1.81, 0.1), &newer).ok());
  ClosureGateSummary summary;
  ASSERT_TRUE(gate.Update(UpdateBudget{}, &summary).ok());
  EXPECT_EQ(gate.closures()[older].verdict, ClosureVerdict::kRejected);
  EXPECT_EQ(gate.closures()[newer].verdict, ClosureVerdict::kDeferred);
  EXPECT_EQ(summary.deferred, 1);
  EXPECT_EQ(summary.rejected, 1);
}

// A deferred closure whose vertex is removed is rejected when a new closure would pair with it,
// and Update goes on.
TEST(OnlineClosureGateTest, ARemovedVertexRejectsItsDeferredClosure) {
  IncrementalOptimizer optimizer(&BuiltinRegistry());
  Corridor(&optimizer);
  const double beyond[3] = {21.0, 0.0, 0.0};
  ASSERT_TRUE(optimizer.AddVertex(21, "VERTEX_SE2", beyond).ok());
  int64_t link = -1;
  ASSERT_TRUE(optimizer.AddFactor(Relative(20, 21, 1.0, 0.3), &link).ok());
  OnlineClosureGate gate(&optimizer);
  int64_t stale = -1, fresh = -1;
  ASSERT_TRUE(gate.Offer(Relative(0, 21, 21.5, 0.05), &stale).ok());
  ASSERT_TRUE(gate.Update().ok());
  ASSERT_EQ(gate.closures()[stale].verdict, ClosureVerdict::kDeferred);
  ASSERT_TRUE(optimizer.RemoveFactor(link).ok());
  ASSERT_TRUE(optimizer.RemoveVertex(21).ok());
  ASSERT_TRUE(gate.Offer(Relative(1, 20, 19.5, 0.05), &fresh).ok());
  ClosureGateSummary summary;
  ASSERT_TRUE(gate.Update(UpdateBudget{}, &summary).ok());
  EXPECT_EQ(gate.closures()[stale].verdict, ClosureVerdict::kRejected);
  EXPECT_EQ(gate.closures()[fresh].verdict, ClosureVerdict::kDeferred);
  EXPECT_EQ(summary.deferred, 1);
}

TEST(OnlineClosureGateTest, RetractedClosuresLeaveTheMapAndStopSupporting) {
  IncrementalOptimizer optimizer(&BuiltinRegistry());
  Corridor(&optimizer);
  OnlineClosureGate gate(&optimizer);
  int64_t first = -1, second = -1, third = -1;
  ASSERT_TRUE(gate.Offer(Relative(0, 20, 20.5, 0.05), &first).ok());
  ASSERT_TRUE(gate.Offer(Relative(1, 20, 19.5, 0.05), &second).ok());
  ASSERT_TRUE(gate.Update().ok());
  ASSERT_EQ(gate.closures()[first].verdict, ClosureVerdict::kAccepted);
  ASSERT_EQ(gate.closures()[second].verdict, ClosureVerdict::kAccepted);
  ASSERT_TRUE(gate.Retract(first).ok());
  ASSERT_TRUE(gate.Retract(second).ok());
  EXPECT_EQ(gate.closures()[first].verdict, ClosureVerdict::kRetracted);
  EXPECT_EQ(gate.closures()[first].key, -1);
  EXPECT_EQ(gate.Retract(first).code(), Status::Code::kNotFound);
  EXPECT_EQ(gate.Retract(99).code(), Status::Code::kNotFound);
  EXPECT_EQ(optimizer.factor_count(), 20);
  // With both gone the map is the uncertain corridor again: a lone closure there waits for
  // support instead of being accepted as near an accepted one.
  ASSERT_TRUE(gate.Offer(Relative(2, 19, 17.4, 0.05), &third).ok());
  ASSERT_TRUE(gate.Update().ok());
  EXPECT_EQ(gate.closures()[third].verdict, ClosureVerdict::kDeferred);
  double pose[3];
  ASSERT_TRUE(optimizer.Estimate(20, pose).ok());
  EXPECT_NEAR(pose[0], 20.0, 1e-6);
}

// A callback that stops the trusted data's Update: nothing is judged until the next Update.
TEST(OnlineClosureGateTest, AStoppedUpdateJudgesNothing) {
  IncrementalOptimizer optimizer(&BuiltinRegistry());
  const double origin[3] = {0.0, 0.0, 0.0};
  const double off[3] = {1.5, 0.4, 0.3};  // far from the odometry's (1, 0, 0): several steps
  ASSERT_TRUE(optimizer.AddVertex(0, "VERTEX_SE2", origin).ok());
  ASSERT_TRUE(optimizer.AddVertex(1, "VERTEX_SE2", off).ok());
  ASSERT_TRUE(optimizer.AddFactor(Relative(0, 1, 1.0, 0.1)).ok());
  OnlineClosureGate gate(&optimizer);
  int64_t ticket = -1;
  ASSERT_TRUE(gate.Offer(Relative(0, 1, 1.0, 0.1), &ticket).ok());
  UpdateBudget stop;
  stop.callback = [](const IncrementalIteration&) { return false; };
  ClosureGateSummary summary;
  ASSERT_TRUE(gate.Update(stop, &summary).ok());
  EXPECT_EQ(summary.last_update.termination, UpdateSummary::Termination::kUserStop);
  EXPECT_EQ(gate.closures()[ticket].verdict, ClosureVerdict::kPending);
  EXPECT_EQ(summary.judged, 0);
  ASSERT_TRUE(gate.Update(UpdateBudget{}, &summary).ok());
  EXPECT_EQ(gate.closures()[ticket].verdict, ClosureVerdict::kAccepted);
}

// A callback that asks to stop on the iteration that converges (the Update reports
// CONVERGENCE) stops the gate all the same.
TEST(OnlineClosureGateTest, AStopOnTheConvergingIterationJudgesNothing) {
  IncrementalOptimizer optimizer(&BuiltinRegistry());
  TwoPoses(&optimizer);  // the guess is the odometry's: one iteration converges
  OnlineClosureGate gate(&optimizer);
  int64_t ticket = -1;
  ASSERT_TRUE(gate.Offer(Relative(0, 1, 1.0, 0.1), &ticket).ok());
  int calls = 0;
  UpdateBudget stop;
  stop.callback = [&calls](const IncrementalIteration&) {
    ++calls;
    return false;
  };
  ClosureGateSummary summary;
  ASSERT_TRUE(gate.Update(stop, &summary).ok());
  EXPECT_EQ(summary.last_update.termination, UpdateSummary::Termination::kConvergence);
  EXPECT_EQ(calls, 1);
  EXPECT_EQ(summary.judged, 0);
  EXPECT_EQ(summary.optimizer_updates, 1);
  EXPECT_EQ(gate.closures()[ticket].verdict, ClosureVerdict::kPending);
}

}  // namespace
}  // namespace cairn
