// The incremental optimizer's map questions (joint marginals, a candidate's gate distance)
// against the batch covariances of the same graph, and OnlineClosureGate's verdicts: a planted
// replay, a deferred closure revived by a later one, the reject and re-check limits, bad input.
#include "cairn/solvers/online_closure_gate.h"

#include <algorithm>
#include <cmath>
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

// Two poses, odometry 0 -> 1 measuring (1, 0, 0) with sigma 0.1 (vertex 0 holds the gauge).
void TwoPoses(IncrementalOptimizer* optimizer) {
  const double origin[3] = {0.0, 0.0, 0.0};
  const double one[3] = {1.0, 0.0, 0.0};
  ASSERT_TRUE(optimizer->AddVertex(0, "VERTEX_SE2", origin).ok());
  ASSERT_TRUE(optimizer->AddVertex(1, "VERTEX_SE2", one).ok());
  ASSERT_TRUE(optimizer->AddFactor(Relative(0, 1, 1.0, 0.1)).ok());
}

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

}  // namespace
}  // namespace cairn
