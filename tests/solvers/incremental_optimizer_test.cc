// IncrementalOptimizer against the batch optimum (Optimize from a chordal guess) of the same
// graph: replayed step by step, in another insertion order, after a retracted loop closure, with
// robust kernels, within budgets; its marginals against ComputeMarginalCovariances; bad input.
#include "cairn/solvers/incremental_optimizer.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <functional>
#include <limits>
#include <memory>
#include <numeric>
#include <random>
#include <vector>

#include "builtin_test_util.h"
#include "cairn/solvers/chordal_initialization.h"
#include "cairn/solvers/covariance.h"
#include "cairn/solvers/optimizer.h"
#include "gtest/gtest.h"
#include "simulation_test_util.h"
#include "test_util.h"

namespace cairn {
namespace {

using testing::BuiltinRegistry;

PoseGraph SimulatedWorld(World world, int poses, unsigned seed = 1) {
  SimulationOptions options = testing::InWorld(world, SimulationOptions());
  options.pose_count = poses;
  options.seed = seed;
  return testing::Simulated(options);
}

// The batch optimum of `graph` (chordal guess, then Optimize to tight tolerances): its chi2.
double BatchChi2(PoseGraph graph) {
  EXPECT_TRUE(InitializeChordal(&graph).ok());
  OptimizerOptions options = OptimizerOptions::FromEstimates();
  options.max_iterations = 500;
  OptimizerSummary summary;
  const Status status = Optimize(&graph, options, &summary);
  EXPECT_TRUE(status.ok()) << status.ToString();
  return summary.final_chi2;
}

// The graph's vertices and factors up to vertex index `count` (exclusive), in id order.
PoseGraph Prefix(const PoseGraph& graph, int count) {
  PoseGraph prefix(&BuiltinRegistry());
  for (int v = 0; v < count; ++v) EXPECT_TRUE(prefix.AddVertex(graph.vertices()[v]).ok());
  for (const Factor& factor : graph.factors()) {
    bool inside = true;
    for (VertexId id : factor.vertices) inside = inside && prefix.FindVertex(id) != nullptr;
    if (inside) {
      EXPECT_TRUE(prefix.AddFactor(factor).ok());
    }
  }
  return prefix;
}

// The factors of `graph` whose highest vertex index is `v` (the step that brings vertex v).
std::vector<Factor> FactorsOfStep(const PoseGraph& graph, int v) {
  std::vector<Factor> step;
  for (const Factor& factor : graph.factors()) {
    int highest = 0;
    for (VertexId id : factor.vertices) highest = std::max(highest, graph.VertexIndex(id));
    if (highest == v) step.push_back(factor);
  }
  return step;
}

double RelativeDifference(double a, double b) { return std::abs(a - b) / std::max(b, 1.0); }

// Every vertex with its (odometry) estimate from the simulation and its factors, one Update per
// step; every `check_every` steps the estimate's chi2 is the batch optimum's of the graph so far.
// Returns the full factorizations; `reeliminations` (when given) receives the relinearizations
// that re-eliminated rows in place.
int ExpectReplayMatchesBatch(const PoseGraph& graph, int check_every,
                             IncrementalOptions options = IncrementalOptions(),
                             int* reeliminations = nullptr) {
  IncrementalOptimizer optimizer(&BuiltinRegistry(), options);
  const int count = static_cast<int>(graph.vertices().size());
  int checks = 0;
  for (int v = 0; v < count; ++v) {
    EXPECT_TRUE(optimizer.AddVertex(graph.vertices()[v]).ok());
    for (const Factor& factor : FactorsOfStep(graph, v))
      EXPECT_TRUE(optimizer.AddFactor(factor).ok());
    UpdateSummary summary;
    const Status status = optimizer.Update(UpdateBudget{}, &summary);
    EXPECT_TRUE(status.ok()) << "step " << v << ": " << status.ToString();
    EXPECT_TRUE(summary.converged()) << "step " << v;
    EXPECT_EQ(summary.shortened_steps, 0) << "step " << v;  // consistent data: the guard is idle
    if (!status.ok()) return -1;
    if (reeliminations != nullptr) *reeliminations += summary.reeliminations;
    if ((v + 1) % check_every != 0 && v + 1 != count) continue;
    double chi2 = 0.0;
    EXPECT_TRUE(optimizer.Chi2(&chi2).ok());
    EXPECT_LT(RelativeDifference(chi2, BatchChi2(Prefix(graph, v + 1))), 1e-6) << "step " << v;
    ++checks;
  }
  EXPECT_GE(checks, 3);
  return optimizer.refactorizations();
}

TEST(IncrementalOptimizerTest, ReplayEqualsTheBatchOptimumAfterUpdates2d) {
  IncrementalOptions options;
  options.relinearize_threshold = 1e-4;
  ExpectReplayMatchesBatch(SimulatedWorld(World::kManhattan, 400), 50, options);
}

TEST(IncrementalOptimizerTest, ReplayEqualsTheBatchOptimumAfterUpdates3d) {
  IncrementalOptions options;
  options.relinearize_threshold = 1e-4;
  ExpectReplayMatchesBatch(SimulatedWorld(World::kSphere, 225), 45, options);
}

// With refreshes only where the data forces them (the gauge, the capacity), the steps go through
// the modifications: row additions, updates, relinearization by downdate/update and by
// re-elimination of the rows it changes. Checked every 10 steps, at the default threshold (0.01
// misses 1e-6 here by up to 1.3x; 1e-4 meets it as well).
TEST(IncrementalOptimizerTest, ModificationsAloneReachTheBatchOptimum) {
  IncrementalOptions options;
  options.refactorize_fraction = 1e6;  // never factorized whole for the work
  options.refresh_fill_ratio = 1e6;
  const PoseGraph manhattan = SimulatedWorld(World::kManhattan, 300);
  int reeliminations = 0;
  const int refactorizations = ExpectReplayMatchesBatch(manhattan, 10, options, &reeliminations);
  EXPECT_GT(refactorizations, 0);
  EXPECT_LT(refactorizations, 30);  // capacity doublings and gauge changes, not every step
  EXPECT_GT(reeliminations, 50);    // the path under test, not only downdates and updates
  const PoseGraph sphere = SimulatedWorld(World::kSphere, 144);
  reeliminations = 0;
  EXPECT_LT(ExpectReplayMatchesBatch(sphere, 12, options, &reeliminations), 30);
  EXPECT_GT(reeliminations, 50);
}

// A vertex that had no factor at a refresh enters the system with its first factor.
TEST(IncrementalOptimizerTest, AVertexWithoutFactorsJoinsLater) {
  const PoseGraph graph = SimulatedWorld(World::kManhattan, 60);
  IncrementalOptimizer optimizer(&BuiltinRegistry());
  for (const Vertex& vertex : graph.vertices()) ASSERT_TRUE(optimizer.AddVertex(vertex).ok());
  std::vector<Factor> later;
  for (const Factor& factor : graph.factors()) {
    const bool last = factor.vertices[0] == graph.vertices().back().id ||
                      factor.vertices[1] == graph.vertices().back().id;
    if (last) {
      later.push_back(factor);
    } else {
      ASSERT_TRUE(optimizer.AddFactor(factor).ok());
    }
  }
  ASSERT_FALSE(later.empty());
  ASSERT_TRUE(optimizer.Update().ok());
  Eigen::MatrixXd covariance;
  EXPECT_EQ(optimizer.MarginalCovariance(graph.vertices().back().id, &covariance).code(),
            Status::Code::kFailedPrecondition);  // no factor: unbounded
  for (const Factor& factor : later) ASSERT_TRUE(optimizer.AddFactor(factor).ok());
  UpdateSummary summary;
  ASSERT_TRUE(optimizer.Update(UpdateBudget{}, &summary).ok());
  EXPECT_TRUE(summary.converged());
  double chi2 = 0.0;
  ASSERT_TRUE(optimizer.Chi2(&chi2).ok());
  EXPECT_LT(RelativeDifference(chi2, BatchChi2(graph)), 1e-6);
  ASSERT_TRUE(optimizer.MarginalCovariance(graph.vertices().back().id, &covariance).ok());
  EXPECT_GT(covariance.trace(), 0.0);
}

TEST(IncrementalOptimizerTest, ANewVertexTiedOnlyToTheGaugeVertexIsAdded) {
  // A star around vertex 0, the gauge: each new vertex's only factor also uses the held vertex,
  // so the factorization's update has no entries (only the new vertex's row is added). CHOLMOD
  // refuses an update without entries; this was an Internal error.
  IncrementalOptimizer optimizer(&BuiltinRegistry());
  const Eigen::Matrix3d information = Eigen::Vector3d(100.0, 100.0, 400.0).asDiagonal();
  const double origin[3] = {0.0, 0.0, 0.0};
  ASSERT_TRUE(optimizer.AddVertex(0, "VERTEX_SE2", origin).ok());
  for (int i = 1; i <= 3; ++i) {
    const double guess[3] = {0.9 * i, 0.1, 0.0};
    ASSERT_TRUE(optimizer.AddVertex(i, "VERTEX_SE2", guess).ok());
    ASSERT_TRUE(
        optimizer.AddFactor(MakeFactor("EDGE_SE2", {0, i}, {1.0 * i, 0.0, 0.1 * i}, information))
            .ok());
    UpdateSummary summary;
    const Status status = optimizer.Update(UpdateBudget{}, &summary);
    ASSERT_TRUE(status.ok()) << "vertex " << i << ": " << status.ToString();
    EXPECT_TRUE(summary.converged());
    EXPECT_EQ(optimizer.refactorizations(), 1);  // the first Update's; then modifications only
    for (int j = 1; j <= i; ++j) {
      double estimate[3];
      ASSERT_TRUE(optimizer.Estimate(j, estimate).ok());
      EXPECT_NEAR(estimate[0], 1.0 * j, 1e-9);
      EXPECT_NEAR(estimate[1], 0.0, 1e-9);
      EXPECT_NEAR(estimate[2], 0.1 * j, 1e-9);
    }
  }
}

TEST(IncrementalOptimizerTest, AReplacedFactorIsAModificationABridgeRemovedARefresh) {
  // A chain 0-1-...-5. Replacing factor 2-3 by one with another measurement (added, then the old
  // one removed, one Update) cannot split the chain: modifications only, and the optimum of the
  // new chain. Removing the bridge 3-4 while adding 0-2 splits it: a refresh gives 4-5 its own
  // gauge.
  IncrementalOptimizer optimizer(&BuiltinRegistry());
  const Eigen::Matrix3d information = Eigen::Vector3d(100.0, 100.0, 400.0).asDiagonal();
  std::vector<int64_t> keys(5);
  for (int i = 0; i <= 5; ++i) {
    const double guess[3] = {1.0 * i, 0.0, 0.0};
    ASSERT_TRUE(optimizer.AddVertex(i, "VERTEX_SE2", guess).ok());
    if (i > 0) {
      ASSERT_TRUE(optimizer
                      .AddFactor(MakeFactor("EDGE_SE2", {i - 1, i}, {1.0, 0.0, 0.0}, information),
                                 &keys[i - 1])
                      .ok());
    }
  }
  ASSERT_TRUE(optimizer.Update().ok());
  const int before = optimizer.refactorizations();
  int64_t replacement = -1;
  ASSERT_TRUE(
      optimizer
          .AddFactor(MakeFactor("EDGE_SE2", {2, 3}, {1.5, 0.0, 0.0}, information), &replacement)
          .ok());
  ASSERT_TRUE(optimizer.RemoveFactor(keys[2]).ok());
  UpdateSummary summary;
  ASSERT_TRUE(optimizer.Update(UpdateBudget{}, &summary).ok());
  EXPECT_TRUE(summary.converged());
  EXPECT_EQ(optimizer.refactorizations(), before);
  double estimate[3];
  ASSERT_TRUE(optimizer.Estimate(5, estimate).ok());
  EXPECT_NEAR(estimate[0], 5.5, 1e-9);  // 0 held at the origin; 2-3 now 1.5 m
  ASSERT_TRUE(optimizer.RemoveFactor(keys[3]).ok());
  ASSERT_TRUE(
      optimizer.AddFactor(MakeFactor("EDGE_SE2", {0, 2}, {2.0, 0.0, 0.0}, information)).ok());
  ASSERT_TRUE(optimizer.Update(UpdateBudget{}, &summary).ok());
  EXPECT_TRUE(summary.converged());
  EXPECT_GT(optimizer.refactorizations(), before);
  double chi2 = 1.0;
  ASSERT_TRUE(optimizer.Chi2(&chi2).ok());
  EXPECT_NEAR(chi2, 0.0, 1e-12);  // every factor still satisfied, 4-5 kept where they were
  ASSERT_TRUE(optimizer.Estimate(5, estimate).ok());
  EXPECT_NEAR(estimate[0], 5.5, 1e-9);
}

TEST(IncrementalOptimizerTest, ABridgeWhoseReplacementIsRemovedAgainSplitsTheMap) {
  // Two triangles 0-1-2 and 3-4-5 joined by the bridge 2-3. A replacement of the bridge added
  // and removed again before the Update replaces nothing: removing the bridge splits the map in
  // two components, each with its own gauge, and every factor stays satisfied.
  IncrementalOptimizer optimizer(&BuiltinRegistry());
  const Eigen::Matrix3d information = Eigen::Vector3d(100.0, 100.0, 400.0).asDiagonal();
  for (int i = 0; i <= 5; ++i) {
    const double guess[3] = {1.0 * i, 0.0, 0.0};
    ASSERT_TRUE(optimizer.AddVertex(i, "VERTEX_SE2", guess).ok());
  }
  int64_t bridge = -1, replacement = -1;
  for (auto [a, b] : {std::pair{0, 1}, std::pair{1, 2}, std::pair{3, 4}, std::pair{4, 5}}) {
    ASSERT_TRUE(
        optimizer.AddFactor(MakeFactor("EDGE_SE2", {a, b}, {1.0, 0.0, 0.0}, information)).ok());
  }
  for (auto [a, b] : {std::pair{0, 2}, std::pair{3, 5}}) {
    ASSERT_TRUE(
        optimizer.AddFactor(MakeFactor("EDGE_SE2", {a, b}, {2.0, 0.0, 0.0}, information)).ok());
  }
  ASSERT_TRUE(
      optimizer.AddFactor(MakeFactor("EDGE_SE2", {2, 3}, {1.0, 0.0, 0.0}, information), &bridge)
          .ok());
  ASSERT_TRUE(optimizer.Update().ok());
  ASSERT_TRUE(
      optimizer
          .AddFactor(MakeFactor("EDGE_SE2", {2, 3}, {1.2, 0.0, 0.0}, information), &replacement)
          .ok());
  ASSERT_TRUE(optimizer.RemoveFactor(replacement).ok());
  ASSERT_TRUE(optimizer.RemoveFactor(bridge).ok());
  const int before = optimizer.refactorizations();
  UpdateSummary summary;
  ASSERT_TRUE(optimizer.Update(UpdateBudget{}, &summary).ok());
  EXPECT_TRUE(summary.converged());
  EXPECT_GT(optimizer.refactorizations(), before);  // a refresh: the gauge of {3, 4, 5}
  double chi2 = 1.0;
  ASSERT_TRUE(optimizer.Chi2(&chi2).ok());
  EXPECT_NEAR(chi2, 0.0, 1e-12);
  for (int i = 0; i <= 5; ++i) {
    double estimate[3];
    ASSERT_TRUE(optimizer.Estimate(i, estimate).ok());
    EXPECT_NEAR(estimate[0], 1.0 * i, 1e-9) << "vertex " << i;
  }
  Eigen::MatrixXd covariance;
  ASSERT_TRUE(optimizer.MarginalCovariance(3, &covariance).ok());
  EXPECT_NEAR(covariance.norm(), 0.0, 1e-12);  // 3 holds its component now
}

// The estimate of every vertex after adding `graph` in one Update, vertices in the given order
// and factors in the given order.
std::vector<std::array<double, kMaxVertexAmbientSize>> SolveAllAtOnce(
    const PoseGraph& graph, const std::vector<int>& vertex_order,
    const std::vector<int>& factor_order) {
  IncrementalOptions options;
  options.relinearize_threshold = 1e-6;
  IncrementalOptimizer optimizer(&BuiltinRegistry(), options);
  for (int v : vertex_order) EXPECT_TRUE(optimizer.AddVertex(graph.vertices()[v]).ok());
  for (int f : factor_order) EXPECT_TRUE(optimizer.AddFactor(graph.factors()[f]).ok());
  UpdateSummary summary;
  EXPECT_TRUE(optimizer.Update(UpdateBudget{}, &summary).ok());
  EXPECT_TRUE(summary.converged());
  std::vector<std::array<double, kMaxVertexAmbientSize>> estimates(graph.vertices().size());
  for (size_t v = 0; v < estimates.size(); ++v)
    EXPECT_TRUE(optimizer.Estimate(graph.vertices()[v].id, estimates[v].data()).ok());
  return estimates;
}

TEST(IncrementalOptimizerTest, InsertionOrderDoesNotChangeTheOptimum) {
  const PoseGraph graph = SimulatedWorld(World::kManhattan, 150);
  std::vector<int> vertices(graph.vertices().size()), factors(graph.factors().size());
  std::iota(vertices.begin(), vertices.end(), 0);
  std::iota(factors.begin(), factors.end(), 0);
  const auto forward = SolveAllAtOnce(graph, vertices, factors);
  std::mt19937 rng(7);
  std::shuffle(vertices.begin(), vertices.end(), rng);
  std::shuffle(factors.begin(), factors.end(), rng);
  const auto shuffled = SolveAllAtOnce(graph, vertices, factors);
  // One step at a time, in id order (the gauge vertex is the lowest id either way).
  IncrementalOptions options;
  options.relinearize_threshold = 1e-6;
  IncrementalOptimizer stepwise(&BuiltinRegistry(), options);
  for (int v = 0; v < static_cast<int>(graph.vertices().size()); ++v) {
    ASSERT_TRUE(stepwise.AddVertex(graph.vertices()[v]).ok());
    for (const Factor& factor : FactorsOfStep(graph, v))
      ASSERT_TRUE(stepwise.AddFactor(factor).ok());
    ASSERT_TRUE(stepwise.Update().ok());
  }
  for (size_t v = 0; v < forward.size(); ++v) {
    std::array<double, kMaxVertexAmbientSize> step{};
    ASSERT_TRUE(stepwise.Estimate(graph.vertices()[v].id, step.data()).ok());
    for (int k = 0; k < 3; ++k) {
      EXPECT_NEAR(shuffled[v][k], forward[v][k], 1e-7) << "vertex " << v;
      EXPECT_NEAR(step[k], forward[v][k], 1e-6) << "vertex " << v;
    }
  }
}

TEST(IncrementalOptimizerTest, RemovingALoopClosureRestoresTheOptimumWithoutIt) {
  const PoseGraph graph = SimulatedWorld(World::kManhattan, 200);
  IncrementalOptions options;
  options.relinearize_threshold = 1e-5;
  IncrementalOptimizer optimizer(&BuiltinRegistry(), options);
  for (const Vertex& vertex : graph.vertices()) ASSERT_TRUE(optimizer.AddVertex(vertex).ok());
  std::vector<int64_t> keys(graph.factors().size());
  for (size_t f = 0; f < keys.size(); ++f)
    ASSERT_TRUE(optimizer.AddFactor(graph.factors()[f], &keys[f]).ok());
  ASSERT_TRUE(optimizer.Update().ok());
  // A wrong loop closure pulls the map; retracting it must give back the map without it.
  Factor wrong = graph.factors().back();
  wrong.vertices = {graph.vertices()[10].id, graph.vertices()[150].id};
  wrong.measurement = {3.0, -2.0, 1.0};
  int64_t key = -1;
  ASSERT_TRUE(optimizer.AddFactor(wrong, &key).ok());
  ASSERT_TRUE(optimizer.Update().ok());
  double with_wrong = 0.0;
  ASSERT_TRUE(optimizer.Chi2(&with_wrong).ok());
  const double batch = BatchChi2(graph);
  EXPECT_GT(with_wrong, 2.0 * batch);
  ASSERT_TRUE(optimizer.RemoveFactor(key).ok());
  EXPECT_EQ(optimizer.RemoveFactor(key).code(), Status::Code::kNotFound);
  UpdateSummary summary;
  ASSERT_TRUE(optimizer.Update(UpdateBudget{}, &summary).ok());
  EXPECT_TRUE(summary.converged());
  double chi2 = 0.0;
  ASSERT_TRUE(optimizer.Chi2(&chi2).ok());
  EXPECT_LT(RelativeDifference(chi2, batch), 1e-6);
  EXPECT_EQ(optimizer.factor_count(), static_cast<int>(graph.factors().size()));
  // A true loop closure of the file removed: the optimum of the graph without it.
  PoseGraph without(&BuiltinRegistry());
  for (const Vertex& vertex : graph.vertices()) ASSERT_TRUE(without.AddVertex(vertex).ok());
  const size_t removed = graph.factors().size() - 3;
  ASSERT_EQ(ClassifyEdge(graph.factors()[removed]), EdgeKind::kLoopClosure);
  for (size_t f = 0; f < graph.factors().size(); ++f) {
    if (f != removed) {
      ASSERT_TRUE(without.AddFactor(graph.factors()[f]).ok());
    }
  }
  ASSERT_TRUE(optimizer.RemoveFactor(keys[removed]).ok());
  ASSERT_TRUE(optimizer.Update().ok());
  ASSERT_TRUE(optimizer.Chi2(&chi2).ok());
  EXPECT_LT(RelativeDifference(chi2, BatchChi2(without)), 1e-6);
}

TEST(IncrementalOptimizerTest, BudgetsAreRespected) {
  const PoseGraph graph = SimulatedWorld(World::kManhattan, 200);
  const auto fresh = [&] {
    auto optimizer = std::make_unique<IncrementalOptimizer>(&BuiltinRegistry());
    for (const Vertex& vertex : graph.vertices()) EXPECT_TRUE(optimizer->AddVertex(vertex).ok());
    for (const Factor& factor : graph.factors()) EXPECT_TRUE(optimizer->AddFactor(factor).ok());
    return optimizer;
  };
  // From the odometry, the loops need several iterations.
  UpdateSummary unlimited;
  ASSERT_TRUE(fresh()->Update(UpdateBudget{}, &unlimited).ok());
  ASSERT_TRUE(unlimited.converged());
  ASSERT_GE(unlimited.iterations, 3);

  UpdateBudget budget;
  budget.max_iterations = 2;
  UpdateSummary summary;
  ASSERT_TRUE(fresh()->Update(budget, &summary).ok());
  EXPECT_EQ(summary.termination, UpdateSummary::Termination::kIterationLimit);
  EXPECT_EQ(summary.iterations, 2);

  int calls = 0;
  budget = UpdateBudget{};
  budget.callback = [&](const IncrementalIteration& iteration) {
    ++calls;
    EXPECT_EQ(iteration.iteration, calls);
    EXPECT_GT(iteration.max_step, 0.0);
    return calls < 2;
  };
  ASSERT_TRUE(fresh()->Update(budget, &summary).ok());
  EXPECT_EQ(summary.termination, UpdateSummary::Termination::kUserStop);
  EXPECT_EQ(summary.iterations, 2);
  EXPECT_EQ(calls, 2);

  budget = UpdateBudget{};
  budget.max_seconds = 1e-9;
  ASSERT_TRUE(fresh()->Update(budget, &summary).ok());
  EXPECT_EQ(summary.termination, UpdateSummary::Termination::kTimeLimit);
  EXPECT_EQ(summary.iterations, 1);

  budget.max_iterations = 0;
  EXPECT_EQ(fresh()->Update(budget, &summary).code(), Status::Code::kInvalidArgument);
  budget = UpdateBudget{};
  budget.max_seconds = -1.0;
  EXPECT_EQ(fresh()->Update(budget, &summary).code(), Status::Code::kInvalidArgument);
}

TEST(IncrementalOptimizerTest, RobustKernelsReachTheBatchRobustOptimum) {
  PoseGraph graph = SimulatedWorld(World::kManhattan, 200);
  OutlierOptions outliers;
  outliers.count = 6;
  outliers.seed = 3;
  std::vector<size_t> planted;
  ASSERT_TRUE(PlantOutlierLoopClosures(outliers, &graph, &planted).ok());
  RobustKernel cauchy;
  cauchy.type = RobustKernel::Type::kCauchy;
  cauchy.width = 1.0;
  int kernels = 0;
  ASSERT_TRUE(SetLoopClosureRobustKernels(cauchy, &graph, &kernels).ok());
  ASSERT_GT(kernels, 6);
  IncrementalOptions options;
  options.relinearize_threshold = 1e-6;
  IncrementalOptimizer optimizer(&BuiltinRegistry(), options);
  for (const Vertex& vertex : graph.vertices()) ASSERT_TRUE(optimizer.AddVertex(vertex).ok());
  for (const Factor& factor : graph.factors()) ASSERT_TRUE(optimizer.AddFactor(factor).ok());
  UpdateBudget budget;
  budget.max_iterations = 200;
  UpdateSummary summary;
  ASSERT_TRUE(optimizer.Update(budget, &summary).ok());
  EXPECT_TRUE(summary.converged());
  // The batch robust solve from the same (odometry) start ends no lower, and started from the
  // incremental estimate it finds nothing to improve: the same robust cost's stationary point.
  PoseGraph batch = graph;
  OptimizerOptions batch_options = OptimizerOptions::FromEstimates();
  batch_options.max_iterations = 500;
  OptimizerSummary batch_summary;
  ASSERT_TRUE(Optimize(&batch, batch_options, &batch_summary).ok());
  PoseGraph incremental(&BuiltinRegistry());
  ASSERT_TRUE(optimizer.ExportGraph(&incremental).ok());
  OptimizerSummary polish;
  ASSERT_TRUE(Optimize(&incremental, batch_options, &polish).ok());
  EXPECT_LE(polish.initial_objective, batch_summary.final_objective * (1.0 + 1e-6));
  EXPECT_GE(polish.final_objective, polish.initial_objective * (1.0 - 1e-9));
  // Without the kernels the outliers pull the map: the robust estimate is a different one.
  double robust_chi2 = 0.0;
  ASSERT_TRUE(optimizer.Chi2(&robust_chi2).ok());
  PoseGraph plain = graph;
  for (size_t f = 0; f < plain.factors().size(); ++f)
    ASSERT_TRUE(plain.SetRobustKernel(f, RobustKernel{}).ok());
  EXPECT_GT(robust_chi2, BatchChi2(plain) * 1.01);
}

TEST(IncrementalOptimizerTest, MarginalsEqualTheBatchCovariances) {
  PoseGraph graph = SimulatedWorld(World::kManhattan, 120);
  IncrementalOptions options;
  options.relinearize_threshold = 1e-8;
  IncrementalOptimizer optimizer(&BuiltinRegistry(), options);
  for (const Vertex& vertex : graph.vertices()) ASSERT_TRUE(optimizer.AddVertex(vertex).ok());
  for (const Factor& factor : graph.factors()) ASSERT_TRUE(optimizer.AddFactor(factor).ok());
  Eigen::MatrixXd covariance;
  EXPECT_EQ(optimizer.MarginalCovariance(graph.vertices()[5].id, &covariance).code(),
            Status::Code::kFailedPrecondition);  // not updated yet
  ASSERT_TRUE(optimizer.Update().ok());
  PoseGraph solved(&BuiltinRegistry());
  ASSERT_TRUE(optimizer.ExportGraph(&solved).ok());
  std::vector<VertexCovariance> batch;
  const std::vector<VertexId> ids = {graph.vertices()[1].id, graph.vertices()[60].id,
                                     graph.vertices()[119].id};
  ASSERT_TRUE(ComputeMarginalCovariances(solved, ids, &batch).ok());
  for (size_t i = 0; i < ids.size(); ++i) {
    ASSERT_TRUE(optimizer.MarginalCovariance(ids[i], &covariance).ok());
    ASSERT_EQ(covariance.rows(), 3);
    EXPECT_LT((covariance - batch[i].covariance).norm(), 1e-6 * (1.0 + batch[i].covariance.norm()))
        << "vertex " << ids[i] << "\n"
        << covariance << "\n"
        << batch[i].covariance;
  }
  EXPECT_EQ(optimizer.MarginalCovariance(123456, &covariance).code(), Status::Code::kNotFound);
  // The gauge vertex is held: zero, as the batch reports it.
  ASSERT_TRUE(optimizer.MarginalCovariance(graph.vertices()[0].id, &covariance).ok());
  EXPECT_EQ(covariance, Eigen::MatrixXd::Zero(3, 3));
}

TEST(IncrementalOptimizerTest, GaugeChangesMatchTheBatchOptimum) {
  const PoseGraph graph = SimulatedWorld(World::kManhattan, 120);
  IncrementalOptimizer optimizer(&BuiltinRegistry());
  // Two halves, apart: each is its own component with its own gauge vertex.
  const int half = 60;
  for (const Vertex& vertex : graph.vertices()) ASSERT_TRUE(optimizer.AddVertex(vertex).ok());
  std::vector<Factor> joining;
  for (const Factor& factor : graph.factors()) {
    const bool first = graph.VertexIndex(factor.vertices[0]) < half;
    const bool second = graph.VertexIndex(factor.vertices[1]) < half;
    if (first == second) {
      ASSERT_TRUE(optimizer.AddFactor(factor).ok());
    } else {
      joining.push_back(factor);
    }
  }
  ASSERT_FALSE(joining.empty());
  ASSERT_TRUE(optimizer.Update().ok());
  // Joined: one component, one gauge vertex.
  for (const Factor& factor : joining) ASSERT_TRUE(optimizer.AddFactor(factor).ok());
  ASSERT_TRUE(optimizer.Update().ok());
  double chi2 = 0.0;
  ASSERT_TRUE(optimizer.Chi2(&chi2).ok());
  EXPECT_LT(RelativeDifference(chi2, BatchChi2(graph)), 1e-6);
  // A pose prior anchors the map instead of its gauge vertex.
  Factor prior = MakeFactor("EDGE_PRIOR_SE2", {graph.vertices()[30].id}, {1.0, 2.0, 0.5},
                            Eigen::Matrix3d::Identity() * 100.0);
  ASSERT_TRUE(optimizer.AddFactor(prior).ok());
  ASSERT_TRUE(optimizer.Update().ok());
  PoseGraph with_prior = graph;
  ASSERT_TRUE(with_prior.AddFactor(prior).ok());
  ASSERT_TRUE(optimizer.Chi2(&chi2).ok());
  EXPECT_LT(RelativeDifference(chi2, BatchChi2(with_prior)), 1e-6);
  std::array<double, kMaxVertexAmbientSize> anchored{};
  ASSERT_TRUE(optimizer.Estimate(graph.vertices()[30].id, anchored.data()).ok());
  EXPECT_NEAR(anchored[0], 1.0, 0.1);
  EXPECT_NEAR(anchored[1], 2.0, 0.1);
}

// A 40-pose arc (1 m steps turning 0.2 rad, the odometry's own guess) and three wrong loop
// closures a hundred times stiffer than the odometry: plain Gauss-Newton runs away (chi2 1.5e8,
// the map 129 m wide where it was 10), the guarded steps are halved and the map stays (chi2
// 1.1e4, 7.5 m; the same run in Python, numbers from there).
double ArcWithWrongClosures(bool shorten_runaway_steps, UpdateSummary* summary, double* extent) {
  IncrementalOptions options;
  options.shorten_runaway_steps = shorten_runaway_steps;
  IncrementalOptimizer optimizer(&BuiltinRegistry(), options);
  const Eigen::Vector3d odometry_information(100.0, 100.0, 400.0);
  double pose[3] = {0.0, 0.0, 0.0};
  for (int i = 0; i < 40; ++i) {
    EXPECT_TRUE(optimizer.AddVertex(i, "VERTEX_SE2", pose).ok());
    if (i > 0) {
      EXPECT_TRUE(optimizer
                      .AddFactor(MakeFactor("EDGE_SE2", {i - 1, i}, {1.0, 0.0, 0.2},
                                            odometry_information.asDiagonal().toDenseMatrix()))
                      .ok());
    }
    pose[0] += std::cos(pose[2]);
    pose[1] += std::sin(pose[2]);
    pose[2] += 0.2;
  }
  EXPECT_TRUE(optimizer.Update().ok());
  const Eigen::Matrix3d stiff = 1e4 * Eigen::Matrix3d::Identity();
  EXPECT_TRUE(
      optimizer.AddFactor(MakeFactor("EDGE_SE2", {25, 36}, {5.51, -5.5, -1.2}, stiff)).ok());
  EXPECT_TRUE(
      optimizer.AddFactor(MakeFactor("EDGE_SE2", {11, 34}, {-9.89, 6.42, 1.78}, stiff)).ok());
  EXPECT_TRUE(
      optimizer.AddFactor(MakeFactor("EDGE_SE2", {4, 18}, {-4.43, -4.9, -0.33}, stiff)).ok());
  EXPECT_TRUE(optimizer.Update(UpdateBudget{}, summary).ok());
  *extent = 0.0;
  for (int i = 0; i < 40; ++i) {
    double estimate[3];
    EXPECT_TRUE(optimizer.Estimate(i, estimate).ok());
    *extent = std::max({*extent, std::abs(estimate[0]), std::abs(estimate[1])});
  }
  double chi2 = 0.0;
  EXPECT_TRUE(optimizer.Chi2(&chi2).ok());
  return chi2;
}

TEST(IncrementalOptimizerTest, RunawayStepsOnWrongClosuresAreShortened) {
  UpdateSummary plain, guarded;
  double plain_extent = 0.0, guarded_extent = 0.0;
  const double plain_chi2 = ArcWithWrongClosures(false, &plain, &plain_extent);
  const double guarded_chi2 = ArcWithWrongClosures(true, &guarded, &guarded_extent);
  EXPECT_EQ(plain.shortened_steps, 0);
  EXPECT_GT(guarded.shortened_steps, 0);
  EXPECT_GT(plain_chi2, 1e7);
  EXPECT_LT(guarded_chi2, 1e-3 * plain_chi2);
  EXPECT_GT(plain_extent, 50.0);
  EXPECT_LT(guarded_extent, 12.0);  // the arc's own extent is about 10 m
}

// A 150-pose chain pulled far by six stiff wrong closures (20 iterations), the closures removed:
// from that map the chain's first steps run away and are taken back, on both relinearization
// paths (the factorization made anew, refactorize_fraction 0.75; rows modified in place, 1e6),
// and its own optimum (chi2 0) is reached, so a step taken back leaves the map and the solved
// step as they were (taking the step back by solving again undid every halving: NO_DECREASE).
void ExpectRecoversAfterWrongClosuresAreRemoved(double refactorize_fraction) {
  IncrementalOptions options;
  options.refactorize_fraction = refactorize_fraction;
  IncrementalOptimizer optimizer(&BuiltinRegistry(), options);
  const Eigen::Matrix3d odometry = Eigen::Vector3d(100.0, 100.0, 400.0).asDiagonal();
  double pose[3] = {0.0, 0.0, 0.0};
  for (int i = 0; i < 150; ++i) {
    ASSERT_TRUE(optimizer.AddVertex(i, "VERTEX_SE2", pose).ok());
    if (i > 0) {
      ASSERT_TRUE(
          optimizer.AddFactor(MakeFactor("EDGE_SE2", {i - 1, i}, {1.0, 0.0, 0.05}, odometry)).ok());
    }
    pose[0] += std::cos(pose[2]);
    pose[1] += std::sin(pose[2]);
    pose[2] += 0.05;
  }
  ASSERT_TRUE(optimizer.Update().ok());
  struct Closure {
    int from, to;
    double x, y, theta;
  };
  const std::vector<Closure> wrong_closures = {
      {70, 76, -7.12, 8.97, -1.13},   {130, 141, 6.55, -1.82, 0.30}, {4, 12, 0.76, -3.41, 1.73},
      {18, 112, -0.93, -7.32, -0.58}, {30, 134, 5.01, -4.39, -0.09}, {17, 39, 9.23, 4.50, 0.25}};
  const Eigen::Matrix3d stiff = 1e4 * Eigen::Matrix3d::Identity();
  std::vector<int64_t> keys;
  for (const Closure& c : wrong_closures) {
    int64_t key = 0;
    ASSERT_TRUE(
        optimizer
            .AddFactor(MakeFactor("EDGE_SE2", {c.from, c.to}, {c.x, c.y, c.theta}, stiff), &key)
            .ok());
    keys.push_back(key);
  }
  UpdateSummary wrong;
  ASSERT_TRUE(optimizer.Update(UpdateBudget{}, &wrong).ok());  // the map pulled far by them
  EXPECT_FALSE(wrong.converged());
  for (int64_t key : keys) ASSERT_TRUE(optimizer.RemoveFactor(key).ok());
  // Back to the chain alone, from that far map: its first steps run away and are taken back.
  UpdateBudget budget;
  budget.max_iterations = 100;
  UpdateSummary summary;
  ASSERT_TRUE(optimizer.Update(budget, &summary).ok());
  EXPECT_GT(summary.shortened_steps, 0);
  EXPECT_TRUE(summary.converged()) << TerminationName(summary.termination);
  double chi2 = 0.0;
  ASSERT_TRUE(optimizer.Chi2(&chi2).ok());
  EXPECT_LT(chi2, 1e-6);
}

TEST(IncrementalOptimizerTest, ATakenBackStepLeavesTheMapAsItWas) {
  ExpectRecoversAfterWrongClosuresAreRemoved(0.75);
  ExpectRecoversAfterWrongClosuresAreRemoved(1e6);
}

TEST(IncrementalOptimizerTest, BadInputIsRefusedAndChangesNothing) {
  IncrementalOptimizer optimizer(&BuiltinRegistry());
  const double origin[3] = {0.0, 0.0, 0.0};
  const double nan[3] = {std::numeric_limits<double>::quiet_NaN(), 0.0, 0.0};
  ASSERT_TRUE(optimizer.AddVertex(0, "VERTEX_SE2", origin).ok());
  ASSERT_TRUE(optimizer.AddVertex(1, "VERTEX_SE2", origin).ok());
  EXPECT_FALSE(optimizer.AddVertex(1, "VERTEX_SE2", origin).ok());  // duplicate id
  EXPECT_FALSE(optimizer.AddVertex(2, "VERTEX_SE2", nan).ok());
  EXPECT_FALSE(optimizer.AddVertex(2, "VERTEX_NOPE", origin).ok());
  EXPECT_EQ(optimizer.vertex_count(), 2);
  const Eigen::Matrix3d information = Eigen::Matrix3d::Identity();
  EXPECT_FALSE(optimizer.AddFactor(MakeFactor("EDGE_SE2", {0, 7}, {1, 0, 0}, information)).ok());
  EXPECT_FALSE(optimizer.AddFactor(MakeFactor("EDGE_NOPE", {0, 1}, {1, 0, 0}, information)).ok());
  EXPECT_FALSE(
      optimizer.AddFactor(MakeFactor("EDGE_SE2", {0, 1}, {nan[0], 0, 0}, information)).ok());
  EXPECT_FALSE(optimizer.AddFactor(MakeFactor("EDGE_SE2", {0, 1}, {1, 0, 0}, -information)).ok());
  EXPECT_FALSE(optimizer.AddFactor(MakeFactor("EDGE_SE2", {0, 0}, {1, 0, 0}, information)).ok());
  EXPECT_EQ(optimizer.factor_count(), 0);
  EXPECT_EQ(optimizer.RemoveFactor(0).code(), Status::Code::kNotFound);
  EXPECT_FALSE(optimizer.AddVertex(5, "VERTEX_SE2", nullptr).ok());
  EXPECT_FALSE(optimizer.Estimate(0, nullptr).ok());
  EXPECT_EQ(optimizer.vertex_count(), 2);
  EXPECT_EQ(optimizer.RemoveVertex(9).code(), Status::Code::kNotFound);
  int64_t key = -1;
  ASSERT_TRUE(
      optimizer.AddFactor(MakeFactor("EDGE_SE2", {0, 1}, {1, 0, 0}, information), &key).ok());
  EXPECT_EQ(optimizer.RemoveVertex(1).code(), Status::Code::kFailedPrecondition);
  ASSERT_TRUE(optimizer.Update().ok());
  std::array<double, kMaxVertexAmbientSize> estimate{};
  ASSERT_TRUE(optimizer.Estimate(1, estimate.data()).ok());
  EXPECT_NEAR(estimate[0], 1.0, 1e-9);
  // A landmark seen from one pose is determined (2 dof, 2 residuals); a pose joined to the map
  // by one landmark observation alone is not (it may turn about the landmark): Update fails and
  // leaves the estimate as it was.
  const double point[2] = {5.0, 5.0};
  const double far_pose[3] = {9.0, 9.0, 0.0};
  ASSERT_TRUE(optimizer.AddVertex(3, "VERTEX_XY", point).ok());
  ASSERT_TRUE(optimizer.AddVertex(4, "VERTEX_SE2", far_pose).ok());
  EXPECT_FALSE(optimizer
                   .AddFactor(MakeFactor("EDGE_SE2_XY", {3, 1}, {4.0, 5.0},
                                         Eigen::Matrix2d::Identity()))
                   .ok());  // the pose comes first
  ASSERT_TRUE(
      optimizer
          .AddFactor(MakeFactor("EDGE_SE2_XY", {1, 3}, {3.0, 0.0}, Eigen::Matrix2d::Identity()))
          .ok());
  int64_t partial = -1;
  ASSERT_TRUE(
      optimizer
          .AddFactor(MakeFactor("EDGE_SE2_XY", {4, 3}, {-1.0, 0.0}, Eigen::Matrix2d::Identity()),
                     &partial)
          .ok());
  ASSERT_TRUE(optimizer.Estimate(1, estimate.data()).ok());
  const std::array<double, kMaxVertexAmbientSize> before = estimate;
  EXPECT_EQ(optimizer.Update().code(), Status::Code::kFailedPrecondition);
  ASSERT_TRUE(optimizer.Estimate(1, estimate.data()).ok());
  EXPECT_EQ(estimate, before);
  // Taking back what made it singular recovers; a vertex in the middle of the list goes too.
  ASSERT_TRUE(optimizer.RemoveFactor(partial).ok());
  const double spare_pose[3] = {1.0, 1.0, 0.0};
  ASSERT_TRUE(optimizer.AddVertex(6, "VERTEX_SE2", spare_pose).ok());
  ASSERT_TRUE(optimizer.RemoveVertex(4).ok());
  int64_t pending = -1;
  ASSERT_TRUE(
      optimizer.AddFactor(MakeFactor("EDGE_SE2", {1, 6}, {0.0, 1.0, 0.0}, information), &pending)
          .ok());
  ASSERT_TRUE(optimizer.RemoveFactor(pending).ok());  // added, never updated
  ASSERT_TRUE(optimizer.RemoveVertex(6).ok());
  EXPECT_TRUE(optimizer.Update().ok());
  EXPECT_EQ(optimizer.vertex_count(), 3);
  ASSERT_TRUE(optimizer.Estimate(3, estimate.data()).ok());
  EXPECT_NEAR(estimate[0], 4.0, 1e-9);  // pose 1 at (1, 0) facing +x sees it 3 m ahead
  EXPECT_NEAR(estimate[1], 0.0, 1e-9);
}

TEST(IncrementalOptimizerTest, VisitEstimatesGivesEveryEstimateInInsertionOrder) {
  // After updates and a vertex removed from the middle of the list (between poses 19 and 20):
  // the visited ids are the remaining ones in the order they were added, each with the
  // estimate Estimate gives.
  const PoseGraph graph = SimulatedWorld(World::kManhattan, 40);
  IncrementalOptimizer optimizer(&BuiltinRegistry());
  const double spare_pose[3] = {3.0, -1.0, 0.5};
  for (int v = 0; v < 40; ++v) {
    ASSERT_TRUE(optimizer.AddVertex(graph.vertices()[v]).ok());
    for (const Factor& factor : FactorsOfStep(graph, v)) {
      ASSERT_TRUE(optimizer.AddFactor(factor).ok());
    }
    if (v == 19) {
      ASSERT_TRUE(optimizer.AddVertex(1000, "VERTEX_SE2", spare_pose).ok());
    }
    if (v % 10 == 9) {
      ASSERT_TRUE(optimizer.Update().ok());
    }
  }
  ASSERT_TRUE(optimizer.AddVertex(1001, "VERTEX_SE2", spare_pose).ok());
  ASSERT_TRUE(optimizer.RemoveVertex(1000).ok());
  std::vector<VertexId> expected_ids;
  for (int v = 0; v < 40; ++v) expected_ids.push_back(graph.vertices()[v].id);
  expected_ids.push_back(1001);
  std::vector<VertexId> ids;
  ASSERT_TRUE(optimizer
                  .VisitEstimates([&](VertexId id, const double* estimate) {
                    ids.push_back(id);
                    std::array<double, kMaxVertexAmbientSize> expected{};
                    ASSERT_TRUE(optimizer.Estimate(id, expected.data()).ok());
                    for (int k = 0; k < 3; ++k) EXPECT_EQ(estimate[k], expected[k]) << id;
                  })
                  .ok());
  EXPECT_EQ(ids, expected_ids);
  EXPECT_EQ(optimizer.VisitEstimates(nullptr).code(), Status::Code::kInvalidArgument);
}

TEST(IncrementalOptimizerTest, InvalidOptionsAreRefusedByUpdate) {
  const double origin[3] = {0.0, 0.0, 0.0};
  const double nan = std::numeric_limits<double>::quiet_NaN();
  for (const auto& set : std::vector<std::function<void(IncrementalOptions*)>>{
           [&](IncrementalOptions* o) { o->relinearize_threshold = 0.0; },
           [&](IncrementalOptions* o) { o->relinearize_threshold = nan; },
           [&](IncrementalOptions* o) { o->refactorize_fraction = -1.0; },
           [&](IncrementalOptions* o) { o->refresh_fill_ratio = nan; }}) {
    IncrementalOptions options;
    set(&options);
    EXPECT_FALSE(options.Validate().ok());
    IncrementalOptimizer optimizer(&BuiltinRegistry(), options);
    ASSERT_TRUE(optimizer.AddVertex(0, "VERTEX_SE2", origin).ok());
    EXPECT_EQ(optimizer.Update().code(), Status::Code::kInvalidArgument);
  }
  UpdateBudget budget;
  budget.max_seconds = nan;
  IncrementalOptimizer optimizer(&BuiltinRegistry());
  EXPECT_EQ(optimizer.Update(budget).code(), Status::Code::kInvalidArgument);
}

}  // namespace
}  // namespace cairn
