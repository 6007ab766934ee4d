// PoseHierarchy end to end: lazy propagation thresholds, insertion order, disconnected input, a
// single vertex, priors, the consistency report, local refinement and bad input.
#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <tuple>

#include "cairn/core/pose.h"
#include "cairn/factors/pose_prior.h"
#include "cairn/factors/position_prior.h"
#include "cairn/factors/relative_pose_se3.h"
#include "cairn/hierarchy/coarse_edge.h"
#include "cairn/hierarchy/hierarchical_solve.h"
#include "cairn/solvers/covariance.h"
#include "cairn/solvers/incremental_optimizer.h"
#include "cairn/solvers/optimizer.h"
#include "hierarchy/hierarchy_test_util.h"

namespace cairn::testing {
namespace {

// A straight chain 0..n-1 along x, 1 m apart, exact odometry.
PoseGraph Chain(int n, VertexId first_id = 0) {
  PoseGraph graph(&BuiltinRegistry());
  for (int i = 0; i < n; ++i) {
    const double pose[3] = {1.0 * i, 0.0, 0.0};
    EXPECT_TRUE(graph.AddVertex(first_id + i, VertexKind::kSE2, pose).ok());
    if (i > 0) {
      EXPECT_TRUE(graph.AddFactor(Se2Edge(first_id + i - 1, first_id + i, 1.0, 0.0, 0.0)).ok());
    }
  }
  return graph;
}

double BatchChi2(const PoseGraph& input) {
  PoseGraph graph = input;
  OptimizerSummary summary;
  const Status status = Optimize(&graph, OptimizerOptions(), &summary);
  EXPECT_TRUE(status.ok()) << status.ToString();
  return summary.final_chi2;
}

// The top level's chi2 after each Update (tracked per coarse edge, only recomputed edges
// re-evaluated) equals a full evaluation of level(top) at that moment.
double TopChi2(const PoseHierarchy& hierarchy) {
  double chi2 = 0.0;
  EXPECT_TRUE(ComputeChi2(hierarchy.level(hierarchy.num_levels() - 1), &chi2).ok());
  return chi2;
}

TEST(HierarchyTopLevel, TrackedChi2MatchesAFullEvaluationAfterEveryUpdate) {
  const PoseGraph graph = SimulatedGraph2(World::kManhattan, 300);
  HierarchyOptions options;
  options.incremental_top_level = false;  // the Gauss-Newton top level tracks its chi2
  auto hierarchy = MakeHierarchy(VertexKind::kSE2, options);
  int optimized = 0, not_optimized = 0;
  ASSERT_TRUE(
      Replay(graph, IdsInOrder(graph), hierarchy.get(), [&](const HierarchyStepStats& stats) {
        const double full = TopChi2(*hierarchy);
        EXPECT_NEAR(stats.top_level_chi2, full, 1e-9 * std::max(1.0, full));
        ++(stats.top_level_optimized ? optimized : not_optimized);
      }).ok());
  EXPECT_GT(optimized, 0);
  EXPECT_GT(not_optimized, 0);
}

TEST(HierarchyTopLevel, TrackedChi2FollowsPosesSetFromOutside) {
  // Without top-level iterations, Update reports the tracked chi2 as it is; moving top nodes
  // with SetNodePose (up or down in chi2) must be seen by the next Update.
  HierarchyOptions options;
  options.incremental_top_level = false;
  options.top_level_iterations = 0;
  auto hierarchy = MakeHierarchy(VertexKind::kSE2, options);
  const PoseGraph graph = SimulatedGraph2(World::kManhattan, 200);
  const int top = hierarchy->num_levels() - 1;
  std::mt19937 rng(11);
  int moves = 0;
  ASSERT_TRUE(
      Replay(graph, IdsInOrder(graph), hierarchy.get(), [&](const HierarchyStepStats& stats) {
        const double full = TopChi2(*hierarchy);
        EXPECT_NEAR(stats.top_level_chi2, full, 1e-9 * std::max(1.0, full));
        if (hierarchy->num_nodes(top) < 2 || ++moves % 7 != 0) return;
        const VertexId id = hierarchy->level(top).vertices()[rng() % hierarchy->num_nodes(top)].id;
        const double* p = hierarchy->NodeEstimate(top, id);
        const double moved[3] = {p[0] + Uniform(&rng, -0.3, 0.3), p[1] + Uniform(&rng, -0.3, 0.3),
                                 p[2]};
        EXPECT_TRUE(hierarchy->SetNodePose(top, id, moved).ok());
      }).ok());
  EXPECT_GT(moves, 20);
}

TEST(HierarchyTopLevel, TheIncrementalTopLevelIsAtItsOptimumAfterEveryUpdate) {
  // The exact incremental top level, given iterations enough to converge and the exact API's
  // relinearization threshold, holds the optimum of the top level's graph after each Update, also
  // after a final pass rebuilt the coarse levels halfway (the engine then starts again from the
  // level).
  const PoseGraph graph = SimulatedGraph2(World::kManhattan, 300);
  HierarchyOptions options;
  options.top_level_iterations = 20;
  options.top_level_relinearize_threshold = IncrementalOptions().relinearize_threshold;
  options.coarse_factor_change = 0.0;  // every recomputed coarse factor reaches the engine
  auto hierarchy = MakeHierarchy(VertexKind::kSE2, options);
  const int top = hierarchy->num_levels() - 1;
  int step = 0, checked = 0;
  ASSERT_TRUE(
      Replay(graph, IdsInOrder(graph), hierarchy.get(), [&](const HierarchyStepStats& stats) {
        EXPECT_TRUE(std::isnan(stats.top_level_chi2));
        if (++step == 150) {
          EXPECT_TRUE(hierarchy->OptimizeLevel0(OptimizerOptions(), nullptr).ok());
          return;
        }
        if (step % 10 != 0 || hierarchy->level(top).factors().empty()) return;
        double online = 0.0;
        ASSERT_TRUE(ComputeChi2(hierarchy->level(top), &online).ok());
        PoseGraph optimized = hierarchy->level(top);
        OptimizerSummary summary;
        ASSERT_TRUE(Optimize(&optimized, OptimizerOptions::FromEstimates(), &summary).ok());
        EXPECT_LE(online - summary.final_chi2, 1e-6 * std::max(1.0, summary.final_chi2))
            << "step " << step;
        ++checked;
      }).ok());
  EXPECT_GE(checked, 25);
}

TEST(HierarchyOnline, SmallCoarseFactorChangesAreNotPassedOn) {
  // Recomputed coarse factors within coarse_factor_change of the version passed on reach neither
  // the level above nor the top level's optimizer: fewer coarse edges recomputed and top-level
  // updates, level 0 as close to the optimum; an infinite threshold leaves the level above and the
  // engine with the versions they were built from or recomputed with for other reasons, and level
  // 0 further off. With two levels only the optimizer's side acts (level 1 is the top).
  // Measured: three levels 372 / 311 / 85 top-level updates, 1836 / 1763 / 895 coarse edges
  // recomputed, level-0 chi2 1294.5 / 1295.5 / 1440.3 (batch 1106.7); two levels 448 / 444 / 246
  // top-level updates, 653 coarse edges each, level-0 chi2 1216.4 / 1216.6 / 1324.3.
  const PoseGraph graph = SimulatedGraph2(World::kManhattan, 600, 4);
  const double batch = BatchChi2(graph);
  struct Run {
    double level0_chi2 = 0.0;
    int top_updates = 0;
    int coarse_edges = 0;  // recomputed
  };
  auto run = [&](int levels, double threshold) {
    HierarchyOptions options;
    options.levels = levels;
    options.coarse_factor_change = threshold;
    auto hierarchy = MakeHierarchy(VertexKind::kSE2, options);
    Run result;
    EXPECT_TRUE(
        Replay(graph, IdsInOrder(graph), hierarchy.get(), [&](const HierarchyStepStats& stats) {
          result.top_updates += stats.top_level_optimized ? 1 : 0;
          result.coarse_edges += stats.coarse_edges_recomputed;
        }).ok());
    EXPECT_TRUE(ComputeChi2(hierarchy->level(0), &result.level0_chi2).ok());
    return result;
  };
  const double never = std::numeric_limits<double>::infinity();
  const Run exact = run(3, 0.0);
  const Run thresholded = run(3, HierarchyOptions().coarse_factor_change);
  const Run frozen = run(3, never);
  // Level-1 edges that moved little do not make the level-2 edges over them stale.
  EXPECT_LT(thresholded.coarse_edges, exact.coarse_edges);
  EXPECT_LT(frozen.coarse_edges, thresholded.coarse_edges);
  EXPECT_LT(thresholded.top_updates, exact.top_updates);
  EXPECT_LT(frozen.top_updates, thresholded.top_updates);
  EXPECT_LT(thresholded.level0_chi2, 1.02 * exact.level0_chi2);
  EXPECT_LT(exact.level0_chi2, 1.3 * batch);
  EXPECT_GT(frozen.level0_chi2, 1.05 * thresholded.level0_chi2);
  // The optimizer's side alone: the same coarse edges recomputed, fewer reach the engine.
  const Run exact_top = run(2, 0.0);
  const Run thresholded_top = run(2, HierarchyOptions().coarse_factor_change);
  const Run frozen_top = run(2, never);
  EXPECT_EQ(thresholded_top.coarse_edges, exact_top.coarse_edges);
  EXPECT_LT(thresholded_top.top_updates, exact_top.top_updates);
  EXPECT_LT(frozen_top.top_updates, thresholded_top.top_updates);
  EXPECT_LT(thresholded_top.level0_chi2, 1.02 * exact_top.level0_chi2);
  EXPECT_GT(frozen_top.level0_chi2, 1.02 * thresholded_top.level0_chi2);
}

// How far the level-(k+1) coarse edge `coarse` is from its union's optimum recomputed from
// scratch over level k (unions solved to convergence): the largest difference of its measurement
// (metres, radians wrapped) and its information's relative (Frobenius) difference.
double DifferenceFromScratch(const PoseHierarchy& hierarchy, int k, const Factor& coarse) {
  std::vector<VertexId> members = hierarchy.GroupMembers(k, coarse.vertices[0]);
  const std::vector<VertexId> other = hierarchy.GroupMembers(k, coarse.vertices[1]);
  members.insert(members.end(), other.begin(), other.end());
  Factor fresh;
  const Status status = ComputeCoarseEdge(hierarchy.level(k), members, coarse.vertices[0],
                                          coarse.vertices[1], 50, &fresh);
  EXPECT_TRUE(status.ok()) << status.ToString();
  if (!status.ok()) return std::numeric_limits<double>::infinity();
  double difference = (coarse.information - fresh.information).norm() / fresh.information.norm();
  for (int i = 0; i < 3; ++i) {
    const double d = coarse.measurement[i] - fresh.measurement[i];
    difference = std::max(difference, std::abs(i == 2 ? WrapAngle(d) : d));
  }
  return difference;
}

// Replays `graph` with `options` (unions solved to convergence) and compares every coarse edge of
// level k+1 with DifferenceFromScratch after every 10th Update; `*compared` counts them. Returns
// how many differ by more than 1e-6.
int EdgesDifferingFromScratch(const PoseGraph& graph, HierarchyOptions options, int k,
                              int* compared) {
  options.coarse_edge_iterations = 50;
  auto hierarchy = MakeHierarchy(VertexKind::kSE2, options);
  int step = 0, differing = 0;
  *compared = 0;
  EXPECT_TRUE(Replay(graph, IdsInOrder(graph), hierarchy.get(), [&](const HierarchyStepStats&) {
                if (++step % 10 != 0) return;
                for (const Factor& coarse : hierarchy->level(k + 1).factors()) {
                  if (coarse.vertices.size() != 2) continue;
                  const double difference = DifferenceFromScratch(*hierarchy, k, coarse);
                  EXPECT_FALSE(std::isnan(difference));
                  differing += !(difference <= 1e-6);
                  ++*compared;
                }
              }).ok());
  return differing;
}

TEST(HierarchyOnline, CoarseEdgesLeftAsTheyAreEqualARecomputationFromScratch) {
  // Online, a group's coarse edges are recomputed when its inside changes, but not when a new
  // member joins it as a leaf (one edge into the group): a leaf leaves the union's marginal on
  // the representatives as it was. With the unions solved to convergence, every coarse edge after
  // every Update must equal the union's optimum computed from scratch.
  HierarchyOptions options;
  options.levels = 2;
  int compared = 0;
  EXPECT_EQ(
      EdgesDifferingFromScratch(SimulatedGraph2(World::kManhattan, 200, 5), options, 0, &compared),
      0);
  EXPECT_GT(compared, 300);
}

TEST(HierarchyOnline, EveryChangedCoarseEdgeReachesTheLevelAboveWithoutAThreshold) {
  // With coarse_factor_change 0 every recomputed level-1 edge is passed on, so every level-2
  // edge after every Update equals its union's optimum recomputed from scratch over level 1;
  // with the default threshold the level above keeps edges over level-1 factors that moved
  // little, and some level-2 edges differ. Measured: 0 of 2567 comparisons (largest difference
  // 5e-9), 17 of 2567 with the default (largest 1.8 mm).
  const PoseGraph graph = SimulatedGraph2(World::kManhattan, 600, 4);
  HierarchyOptions exact;
  exact.coarse_factor_change = 0.0;
  int compared = 0;
  EXPECT_EQ(EdgesDifferingFromScratch(graph, exact, 1, &compared), 0);
  EXPECT_GT(compared, 100);
  EXPECT_GT(EdgesDifferingFromScratch(graph, HierarchyOptions(), 1, &compared), 0);
  EXPECT_GT(compared, 100);
}

TEST(HierarchyTopLevel, AOneLevelHierarchyIsTheExactIncrementalOptimizer) {
  // With one level, level 0 is the top and the incremental top level is the library's exact
  // incremental API: after the replay level 0 is the batch optimum, with no final pass, also
  // after RefineAround changed it in between (the engine starts again from the level).
  const PoseGraph graph = SimulatedGraph2(World::kManhattan, 150, 6);
  HierarchyOptions options;
  options.levels = 1;
  options.top_level_iterations = 20;
  auto hierarchy = MakeHierarchy(VertexKind::kSE2, options);
  int step = 0;
  ASSERT_TRUE(Replay(graph, IdsInOrder(graph), hierarchy.get(), [&](const HierarchyStepStats&) {
                if (++step == 100) {
                  EXPECT_TRUE(hierarchy->RefineAround(graph.vertices()[50].id, 2, nullptr).ok());
                }
              }).ok());
  double online = 0.0;
  ASSERT_TRUE(ComputeChi2(hierarchy->level(0), &online).ok());
  const double batch = BatchChi2(graph);
  EXPECT_NEAR(online, batch, 1e-6 * batch);
}

// Root-mean-square distance between the positions of `a` and `b` (same vertices, same gauge).
double PositionRms(const PoseGraph& a, const PoseGraph& b) {
  double sum = 0.0;
  for (const Vertex& v : a.vertices()) {
    const Vertex* w = b.FindVertex(v.id);
    EXPECT_NE(w, nullptr);
    if (w == nullptr) continue;
    sum +=
        std::pow(v.estimate[0] - w->estimate[0], 2) + std::pow(v.estimate[1] - w->estimate[1], 2);
  }
  return std::sqrt(sum / a.vertices().size());
}

TEST(HierarchyOnline, RobustKernelsKeepWrongLoopClosuresFromBendingTheMap) {
  // 15 wrong loop closures (identity measurements between random far-apart poses) planted in a
  // simulated Manhattan replay; every loop closure carries DCS. Online, without the final pass,
  // level 0 ends closer to the optimum of the graph without them than with the squared loss
  // (measured: 1.31 m rms against 2.17 m), the coarse edges across a robust closure robust
  // themselves; the final pass reaches the batch robust objective (measured 467.97 against
  // 464.15 from the chordal guess, 0.20 m from the clean optimum; the squared loss 1.66 m).
  const PoseGraph clean = SimulatedGraph2(World::kManhattan, 300, 8);
  PoseGraph clean_optimum = clean;
  OptimizerSummary clean_summary;
  ASSERT_TRUE(Optimize(&clean_optimum, OptimizerOptions(), &clean_summary).ok());
  PoseGraph corrupted = clean;
  std::mt19937 rng(17);
  for (int planted = 0; planted < 15;) {
    const int a = static_cast<int>(rng() % 300), b = static_cast<int>(rng() % 300);
    if (std::abs(a - b) < 30) continue;
    ASSERT_TRUE(corrupted.AddFactor(Se2Edge(std::min(a, b), std::max(a, b), 0.0, 0.0, 0.0)).ok());
    ++planted;
  }
  std::vector<double> online_rms, final_rms, final_objective, batch_objective;
  for (RobustKernel::Type type : {RobustKernel::Type::kNone, RobustKernel::Type::kDcs}) {
    PoseGraph graph(&corrupted.registry());
    for (const Vertex& v : corrupted.vertices()) ASSERT_TRUE(graph.AddVertex(v).ok());
    for (Factor factor : corrupted.factors()) {
      if (std::abs(factor.vertices[0] - factor.vertices[1]) > 1) factor.robust.type = type;
      ASSERT_TRUE(graph.AddFactor(factor).ok());
    }
    auto hierarchy = MakeHierarchy(VertexKind::kSE2);
    ASSERT_TRUE(Replay(graph, IdsInOrder(graph), hierarchy.get()).ok());
    online_rms.push_back(PositionRms(hierarchy->level(0), clean_optimum));
    int robust_coarse = 0;  // coarse edges across a robust closure are robust
    for (int k = 1; k < hierarchy->num_levels(); ++k) {
      for (const Factor& f : hierarchy->level(k).factors()) robust_coarse += f.robust.type == type;
    }
    if (type != RobustKernel::Type::kNone) {
      EXPECT_GT(robust_coarse, 0);
    }
    // Build and the Gauss-Newton top level online go through the kernels too; run here for the
    // sanitizers (their recomputed coarse edges replace cost and loss objects the top level's
    // problem points at: a stale pointer there is a use-after-free), their maps only checked to
    // stay within a few metres of the clean optimum.
    auto built = MakeHierarchy(VertexKind::kSE2);
    ASSERT_TRUE(built->Build(graph, nullptr).ok());
    HierarchyOptions gauss_newton_top;
    gauss_newton_top.incremental_top_level = false;
    auto replayed = MakeHierarchy(VertexKind::kSE2, gauss_newton_top);
    ASSERT_TRUE(Replay(graph, IdsInOrder(graph), replayed.get()).ok());
    EXPECT_LT(PositionRms(replayed->level(0), clean_optimum), 3.0);
    OptimizerSummary summary;
    ASSERT_TRUE(hierarchy->OptimizeLevel0(OptimizerOptions(), &summary).ok());
    final_objective.push_back(summary.final_objective);
    final_rms.push_back(PositionRms(hierarchy->level(0), clean_optimum));
    PoseGraph batch = graph;
    OptimizerSummary batch_summary;
    ASSERT_TRUE(Optimize(&batch, OptimizerOptions(), &batch_summary).ok());
    batch_objective.push_back(batch_summary.final_objective);
  }
  EXPECT_LT(online_rms[1], 0.7 * online_rms[0]);
  EXPECT_LT(final_rms[1], 0.3);
  EXPECT_GT(final_rms[0], 1.0);  // the squared loss is bent by the wrong closures
  EXPECT_LT(final_objective[1], 1.02 * batch_objective[1]);
}

TEST(HierarchyPropagation, AGroupMovesExactlyWhenAThresholdIsCrossed) {
  // Two levels; groups {0,1,2} and {3,4,5}.
  HierarchyOptions options;
  options.levels = 2;
  options.propagation_translation = 0.05;
  options.propagation_rotation = 2.0 * M_PI / 180.0;
  auto hierarchy = MakeHierarchy(VertexKind::kSE2, options);
  ASSERT_TRUE(hierarchy->Build(Chain(6), nullptr).ok());
  ASSERT_EQ(hierarchy->GroupMembers(0, 3), (std::vector<VertexId>{3, 4, 5}));
  auto x_of = [&](VertexId id) { return hierarchy->NodeEstimate(0, id)[0]; };
  auto move_coarse = [&](double dx, double dtheta) {
    const double* p = hierarchy->NodeEstimate(1, 3);
    const double moved[3] = {p[0] + dx, p[1], p[2] + dtheta};
    EXPECT_TRUE(hierarchy->SetNodePose(1, 3, moved).ok());
    HierarchyStepStats stats;
    EXPECT_TRUE(hierarchy->PropagateCorrections(&stats).ok());
    return stats;
  };
  // 4 cm: below the 5 cm threshold, nothing moves.
  HierarchyStepStats stats = move_coarse(0.04, 0.0);
  EXPECT_EQ(stats.groups_moved, 0);
  EXPECT_DOUBLE_EQ(x_of(3), 3.0);
  // Another 2 cm: the coarse node is now 6 cm from its representative; the group moves rigidly.
  stats = move_coarse(0.02, 0.0);
  EXPECT_EQ(stats.groups_moved, 1);
  EXPECT_EQ(stats.level0_vertices_moved, 3);
  EXPECT_NEAR(x_of(3), 3.06, 1e-12);
  EXPECT_NEAR(x_of(4), 4.06, 1e-12);
  EXPECT_NEAR(x_of(5), 5.06, 1e-12);
  EXPECT_DOUBLE_EQ(x_of(2), 2.0);  // the other group stays
  // Rotation: 1.9 degrees stays, 2.1 degrees moves (the members swing about the representative).
  const double degree = M_PI / 180.0;
  stats = move_coarse(0.0, 1.9 * degree);
  EXPECT_EQ(stats.groups_moved, 0);
  stats = move_coarse(0.0, 0.2 * degree);
  EXPECT_EQ(stats.groups_moved, 1);
  EXPECT_NEAR(hierarchy->NodeEstimate(0, 3)[2], 2.1 * degree, 1e-12);
  EXPECT_NEAR(hierarchy->NodeEstimate(0, 4)[1], std::sin(2.1 * degree), 1e-12);
}

TEST(HierarchyOnline, InsertionOrderDoesNotChangeTheFinalOptimum) {
  const PoseGraph graph = SimulatedGraph2(World::kManhattan, 80, 7);
  const double batch = BatchChi2(graph);
  auto built = MakeHierarchy(VertexKind::kSE2);
  ASSERT_TRUE(built->Build(graph, nullptr).ok());
  auto in_order = MakeHierarchy(VertexKind::kSE2);
  ASSERT_TRUE(Replay(graph, IdsInOrder(graph), in_order.get()).ok());
  std::vector<VertexId> shuffled = IdsInOrder(graph);
  std::mt19937 rng(11);
  std::shuffle(shuffled.begin(), shuffled.end(), rng);
  auto out_of_order = MakeHierarchy(VertexKind::kSE2);
  ASSERT_TRUE(Replay(graph, shuffled, out_of_order.get()).ok());
  for (PoseHierarchy* h : {built.get(), in_order.get(), out_of_order.get()}) {
    OptimizerSummary summary;
    const Status status = h->OptimizeLevel0(OptimizerOptions(), &summary);
    ASSERT_TRUE(status.ok()) << status.ToString();
    EXPECT_NEAR(summary.final_chi2, batch, 1e-6 * batch);
    // The coarse levels follow the final pass: every coarse node on its representative.
    for (int k = 1; k < h->num_levels(); ++k) {
      for (const Vertex& v : h->level(k).vertices())
        EXPECT_EQ(v.estimate, h->level(0).FindVertex(v.id)->estimate);
    }
  }
}

// HOG-Man's online settings: lazy propagation at 5 cm / 2 degrees, level-0 groups moved
// rigidly, the new node alone refined, the top level by Gauss-Newton when its chi2 rose, every
// recomputed coarse edge passed on.
HierarchyOptions HogManOnlineOptions() {
  HierarchyOptions options;
  options.propagation_translation = 0.05;
  options.propagation_rotation = 2.0 * M_PI / 180.0;
  options.refine_moved_from_level = 1;
  options.online_refine_radius = 0;
  options.incremental_top_level = false;
  options.coarse_factor_change = 0.0;  // every recomputed coarse edge passed on
  return options;
}

double OnlineLevel0Chi2(const PoseGraph& graph, const HierarchyOptions& options) {
  auto hierarchy = MakeHierarchy(VertexKind::kSE2, options);
  EXPECT_TRUE(Replay(graph, IdsInOrder(graph), hierarchy.get()).ok());
  double online = 0.0;
  EXPECT_TRUE(ComputeChi2(hierarchy->level(0), &online).ok());
  return online;
}

TEST(HierarchyOnline, OnlineLevel0StaysCloseToTheBatchOptimum) {
  // Without the final pass, the defaults (fine propagation thresholds, moved level-0 groups
  // refined, the exact incremental top level) keep level 0 near the optimum; HOG-Man's settings
  // leave it several times above.
  // Measured: 300 poses 1.17x (HOG-Man's settings 2.96x), 600 poses 1.17x (2.94x).
  for (const auto& [poses, seed, bound] : {std::tuple{300, 9u, 1.3}, std::tuple{600, 4u, 1.3}}) {
    const PoseGraph graph = SimulatedGraph2(World::kManhattan, poses, seed);
    const double batch = BatchChi2(graph);
    const double defaults = OnlineLevel0Chi2(graph, HierarchyOptions());
    const double hog_man = OnlineLevel0Chi2(graph, HogManOnlineOptions());
    EXPECT_LT(defaults, bound * batch) << poses << " poses";
    EXPECT_LT(defaults, 0.6 * hog_man) << poses << " poses";
    EXPECT_GT(defaults, batch * (1.0 - 1e-9)) << poses << " poses";  // no lower than the optimum
  }
}

TEST(HierarchyOnline, RefinementBudgetSpreadsTheWorkAndKeepsTheOptimumReachable) {
  // A budget of 1 moved node per level and step leaves most corrections in the backlog for later
  // steps; level 0 still ends near the optimum, and the final pass reaches it exactly.
  const PoseGraph graph = SimulatedGraph2(World::kManhattan, 120, 9);
  const double batch = BatchChi2(graph);
  HierarchyOptions options;
  options.online_refine_max_seeds = 1;
  auto hierarchy = MakeHierarchy(VertexKind::kSE2, options);
  ASSERT_TRUE(Replay(graph, IdsInOrder(graph), hierarchy.get()).ok());
  double online = 0.0;
  ASSERT_TRUE(ComputeChi2(hierarchy->level(0), &online).ok());
  EXPECT_LT(online, 4.0 * batch);
  OptimizerSummary summary;
  ASSERT_TRUE(hierarchy->OptimizeLevel0(OptimizerOptions(), &summary).ok());
  EXPECT_NEAR(summary.final_chi2, batch, 1e-6 * batch);
}

TEST(HierarchyOnline, DisconnectedInputIsOneHierarchyPerComponent) {
  PoseGraph graph = Chain(12);
  const PoseGraph second = Chain(10, 100);
  for (const Vertex& v : second.vertices()) ASSERT_TRUE(graph.AddVertex(v).ok());
  for (const Factor& f : second.factors()) ASSERT_TRUE(graph.AddFactor(f).ok());
  // A disturbed loop in the second component, so it has something to optimize.
  ASSERT_TRUE(graph.AddFactor(Se2Edge(100, 109, 9.1, 0.2, 0.05)).ok());
  auto hierarchy = MakeHierarchy(VertexKind::kSE2);
  ASSERT_TRUE(Replay(graph, IdsInOrder(graph), hierarchy.get()).ok());
  const int top = hierarchy->num_levels() - 1;
  VertexId a = -1, b = -1;
  for (VertexId id : {0, 5, 11}) {
    ASSERT_TRUE(hierarchy->AncestorAt(id, top, &a));
    EXPECT_LT(a, 100);
  }
  for (VertexId id : {100, 105, 109}) {
    ASSERT_TRUE(hierarchy->AncestorAt(id, top, &b));
    EXPECT_GE(b, 100);
  }
  EXPECT_EQ(hierarchy->level(top).ConnectedComponents().size(), 2u);
  // The first component is exact and untouched by the second's loop.
  double chi2_first = 0.0;
  ASSERT_TRUE(ComputeChi2(Chain(12), &chi2_first).ok());
  EXPECT_DOUBLE_EQ(hierarchy->NodeEstimate(0, 11)[0], 11.0);
  OptimizerSummary summary;
  ASSERT_TRUE(hierarchy->OptimizeLevel0(OptimizerOptions(), &summary).ok());
  EXPECT_NEAR(summary.final_chi2, BatchChi2(graph), 1e-9 + 1e-6 * BatchChi2(graph));
  std::vector<VertexCovariance> covariances;
  ASSERT_TRUE(hierarchy->ComputeLevelCovariances(1, {}, &covariances).ok());
  int gauges = 0;
  for (const VertexCovariance& c : covariances) gauges += c.gauge ? 1 : 0;
  EXPECT_EQ(gauges, 2);  // one gauge node per component
}

TEST(HierarchyOnline, SingleVertexIsOneNodeOnEveryLevel) {
  auto hierarchy = MakeHierarchy(VertexKind::kSE3);
  const double pose[7] = {1, 2, 3, 0, 0, 0, 1};
  ASSERT_TRUE(hierarchy->AddVertex(42, pose).ok());
  HierarchyStepStats stats;
  ASSERT_TRUE(hierarchy->Update(&stats).ok());
  EXPECT_EQ(stats.new_vertices, 1);
  EXPECT_EQ(stats.new_groups, hierarchy->num_levels() - 1);
  for (int k = 0; k < hierarchy->num_levels(); ++k) {
    EXPECT_EQ(hierarchy->num_nodes(k), 1);
    ASSERT_EQ(hierarchy->level(k).vertices().size(), 1u);
    EXPECT_EQ(hierarchy->level(k).vertices()[0].id, 42);
    EXPECT_TRUE(hierarchy->level(k).factors().empty());
  }
  ASSERT_TRUE(hierarchy->RefineAround(42, -1, &stats).ok());
  OptimizerSummary summary;
  ASSERT_TRUE(hierarchy->OptimizeLevel0(OptimizerOptions(), &summary).ok());
  EXPECT_EQ(hierarchy->NodeEstimate(0, 42)[2], 3.0);
  ConsistencyReport report;
  ASSERT_TRUE(hierarchy->ComputeConsistencyReport(1, OptimizerOptions(), &report).ok());
  EXPECT_TRUE(report.entries.empty());
}

TEST(HierarchyPriors, FullPriorsBecomeCoarsePriorsAndPositionPriorsStayAtLevel0) {
  PoseGraph graph = Chain(15);
  // Full pose priors at both ends disagreeing with the odometry by 0.3 m: nothing is held.
  for (auto [id, x] : {std::pair{0, 0.0}, std::pair{14, 14.3}}) {
    Factor prior;
    prior.tag = kPosePriorSE2Tag;
    prior.vertices = {id};
    prior.measurement = {x, 0.0, 0.0};
    prior.information = Eigen::Vector3d(50, 50, 500).asDiagonal();
    ASSERT_TRUE(graph.AddFactor(prior).ok());
  }
  // One position-only prior in the middle: it does not pin its group, so no coarse prior.
  Factor position;
  position.tag = kPositionPriorSE2Tag;
  position.vertices = {7};
  position.measurement = {7.1, 0.1};
  position.information = Eigen::Matrix2d::Identity() * 10.0;
  ASSERT_TRUE(graph.AddFactor(position).ok());

  auto hierarchy = MakeHierarchy(VertexKind::kSE2);
  ASSERT_TRUE(Replay(graph, IdsInOrder(graph), hierarchy.get()).ok());
  for (int k = 1; k < hierarchy->num_levels(); ++k) {
    int priors = 0;
    for (const Factor& f : hierarchy->level(k).factors()) {
      EXPECT_NE(f.tag, kPositionPriorSE2Tag);
      priors += f.tag == kPosePriorSE2Tag ? 1 : 0;
    }
    EXPECT_EQ(priors, 2) << "level " << k;
  }
  // The coarse level feels the priors: the far end's coarse node is pulled towards x = 14.3.
  VertexId top_of_end = -1;
  const int top = hierarchy->num_levels() - 1;
  ASSERT_TRUE(hierarchy->AncestorAt(14, top, &top_of_end));
  // Chain(15)'s odometry puts vertex i at x = i; the priors stretch it by 0.3 m over 14 m
  // (measured: node 9 at 9.183, the linear share 9 / 14 * 0.3 = 0.193).
  const double stretch = hierarchy->NodeEstimate(top, top_of_end)[0] - top_of_end;
  EXPECT_GT(stretch, 0.1) << "node " << top_of_end;
  EXPECT_LT(stretch, 0.3) << "node " << top_of_end;
  // With priors, nothing is held at the coarse levels: every covariance is a real one.
  std::vector<VertexCovariance> covariances;
  ASSERT_TRUE(hierarchy->ComputeLevelCovariances(top, {}, &covariances).ok());
  for (const VertexCovariance& c : covariances) EXPECT_FALSE(c.gauge);
  OptimizerSummary summary;
  ASSERT_TRUE(hierarchy->OptimizeLevel0(OptimizerOptions(), &summary).ok());
  EXPECT_NEAR(summary.final_chi2, BatchChi2(graph), 1e-6 * BatchChi2(graph));
  EXPECT_TRUE(summary.constant_vertices.empty());
  EXPECT_GT(hierarchy->NodeEstimate(0, 14)[0], 14.1);
}

TEST(HierarchyConsistency, ACoarseChainIsExactlyAsUncertainAsTheFullOne) {
  // No loops: each coarse edge composes the odometry between two representatives once, so the
  // coarse marginals equal the full ones and only the 3-sigma tail (0.27%) is outside.
  const PoseGraph graph = SimulatedGraph2(World::kCorridor, 40, 5);
  HierarchyOptions options;
  options.levels = 2;
  options.consistency_samples = 4000;
  auto hierarchy = MakeHierarchy(VertexKind::kSE2, options);
  ASSERT_TRUE(hierarchy->Build(graph, nullptr).ok());
  ConsistencyReport report;
  const Status status = hierarchy->ComputeConsistencyReport(1, OptimizerOptions(), &report);
  ASSERT_TRUE(status.ok()) << status.ToString();
  EXPECT_EQ(report.entries.size(),
            static_cast<size_t>(hierarchy->num_nodes(1) - 1));  // less the gauge
  EXPECT_GT(report.mean_full_mass_outside_coarse, 0.0005);
  EXPECT_LT(report.mean_full_mass_outside_coarse, 0.006);
  EXPECT_LT(report.mean_coarse_volume_outside_full, 0.002);
}

// A 3D chain 0..n-1 with random orientations and random informations, exact measurements (the
// estimates are the optimum).
PoseGraph Se3Chain(int n, uint32_t seed) {
  PoseGraph graph(&BuiltinRegistry());
  std::mt19937 rng(seed);
  SE3 pose(Eigen::Vector3d(1, -2, 0.5), RandomQuaternion(&rng));
  const SE3 step(
      Eigen::Vector3d(1.0, 0.3, -0.2),
      Eigen::Quaterniond(Eigen::AngleAxisd(0.4, Eigen::Vector3d(0.3, -0.5, 1.0).normalized())));
  for (int i = 0; i < n; ++i) {
    double x[7];
    pose.ToArray(x);
    EXPECT_TRUE(graph.AddVertex(i, VertexKind::kSE3, x).ok());
    if (i > 0) {
      Factor f;
      f.tag = kRelativePoseSE3Tag;
      f.vertices = {i - 1, i};
      f.measurement.resize(7);
      step.ToArray(f.measurement.data());
      f.information = RandomInformation(6, &rng, 20.0);
      EXPECT_TRUE(graph.AddFactor(f).ok());
    }
    pose = pose * step;
  }
  return graph;
}

TEST(HierarchyConsistency, A3dCoarseChainHasExactlyTheFullMarginals) {
  // Known answer for the tangent conventions: on a tree each coarse edge composes the chain
  // between two representatives once, so its coarse marginals (world-frame translation and
  // rotation vector, from the coarse graph's EDGE_SE3:QUAT factors) must equal the full ones.
  const PoseGraph graph = Se3Chain(13, 7);
  HierarchyOptions options;
  options.levels = 3;
  auto hierarchy = MakeHierarchy(VertexKind::kSE3, options);
  ASSERT_TRUE(hierarchy->Build(graph, nullptr).ok());
  for (int k = 1; k < 3; ++k) {
    std::vector<VertexId> ids;
    for (const Vertex& v : hierarchy->level(k).vertices()) {
      if (v.id != 0) ids.push_back(v.id);  // 0 is the gauge on every level
    }
    ASSERT_GE(ids.size(), 1u);
    std::vector<VertexCovariance> coarse, full;
    ASSERT_TRUE(hierarchy->ComputeLevelCovariances(k, ids, &coarse).ok());
    ASSERT_TRUE(ComputeMarginalCovariances(graph, ids, &full).ok());
    for (size_t i = 0; i < ids.size(); ++i) {
      EXPECT_LT((coarse[i].covariance - full[i].covariance).norm(),
                1e-6 * full[i].covariance.norm())
          << "level " << k << " node " << ids[i] << "\ncoarse\n"
          << coarse[i].covariance << "\nfull\n"
          << full[i].covariance;
    }
  }
}

// Noisy 3D loops (0.05 rad, 0.2 m per axis) from odometry-composed estimates.
PoseGraph NoisySphere(int poses, uint32_t seed) {
  SimulationOptions sim;
  sim.world = World::kSphere;
  sim.pose_count = poses;
  sim.seed = seed;
  sim.rotation_sigma = 0.05;
  sim.translation_sigma = 0.2;
  return Simulated(sim);
}

TEST(HierarchyConsistency, TheFinalPassLeavesEveryCoarseLevelAtItsOptimum) {
  // Noisy 3D loops: after OptimizeLevel0 every coarse level summarizes the optimized level 0
  // (factors linearized there, means its relative poses), so it has no residual and its own
  // optimum is where it is; HOG-Man's recomputation (union iterations) leaves a residual.
  PoseGraph graph = NoisySphere(120, 11);
  for (const bool summarize : {true, false}) {
    HierarchyOptions options;
    options.final_pass_summarizes_optimum = summarize;
    auto hierarchy = MakeHierarchy(VertexKind::kSE3, options);
    ASSERT_TRUE(hierarchy->Build(graph, nullptr).ok());
    OptimizerSummary summary;
    ASSERT_TRUE(hierarchy->OptimizeLevel0(OptimizerOptions(), &summary).ok());
    ASSERT_GT(summary.final_chi2, 1.0);
    for (int k = 1; k < hierarchy->num_levels(); ++k) {
      double chi2 = 0.0;
      ASSERT_TRUE(ComputeChi2(hierarchy->level(k), &chi2).ok());
      if (summarize) {
        EXPECT_LT(chi2, 1e-9 * summary.final_chi2) << "level " << k;
        PoseGraph copy = hierarchy->level(k);
        OptimizerSummary coarse;
        ASSERT_TRUE(Optimize(&copy, OptimizerOptions(), &coarse).ok());
        EXPECT_LT(coarse.initial_chi2 - coarse.final_chi2, 1e-9 * summary.final_chi2)
            << "level " << k;
      } else if (k == 1) {
        EXPECT_GT(chi2, 1e-3 * summary.final_chi2);
      }
    }
  }
}

TEST(HierarchyBuild, MoreRoundsBringLevel0AndTheTopLevelToTheirOptimum) {
  // Noisy 3D loops from odometry-composed estimates: each further round recomputes the coarse
  // factors from the refined level 0, so level 0 ends closer to the batch optimum; the top level
  // is at its own optimum after every round.
  PoseGraph graph = NoisySphere(200, 5);
  const double batch = BatchChi2(graph);
  std::vector<double> level0_chi2;
  for (const int rounds : {1, 3}) {
    HierarchyOptions options;
    options.build_rounds = rounds;
    auto hierarchy = MakeHierarchy(VertexKind::kSE3, options);
    ASSERT_TRUE(hierarchy->Build(graph, nullptr).ok());
    double chi2 = 0.0;
    ASSERT_TRUE(ComputeChi2(hierarchy->level(0), &chi2).ok());
    level0_chi2.push_back(chi2);
    PoseGraph top = hierarchy->level(hierarchy->num_levels() - 1);
    OptimizerSummary summary;
    ASSERT_TRUE(Optimize(&top, OptimizerOptions(), &summary).ok());
    EXPECT_LT(summary.initial_chi2 - summary.final_chi2, 1e-3 * summary.final_chi2 + 1e-9)
        << rounds << " rounds";
  }
  // Measured: batch 1077, level 0 after 1 round 24132, after 3 rounds 1331.
  EXPECT_LT(level0_chi2[1], 0.5 * level0_chi2[0]);
  EXPECT_LT(level0_chi2[1], 2.0 * batch);
}

TEST(HierarchyConsistency, WithLoopsEntriesAreProbabilitiesAndReproducible) {
  const PoseGraph graph = SimulatedGraph2(World::kManhattan, 150, 2);
  HierarchyOptions options;
  options.consistency_samples = 2000;
  auto hierarchy = MakeHierarchy(VertexKind::kSE2, options);
  ASSERT_TRUE(hierarchy->Build(graph, nullptr).ok());
  ConsistencyReport report;
  ASSERT_TRUE(hierarchy->ComputeConsistencyReport(2, OptimizerOptions(), &report).ok());
  ASSERT_FALSE(report.entries.empty());
  for (const ConsistencyEntry& e : report.entries) {
    EXPECT_GE(e.full_mass_outside_coarse, 0.0);
    EXPECT_LE(e.full_mass_outside_coarse, 1.0);
    EXPECT_GE(e.coarse_volume_outside_full, 0.0);
    EXPECT_LE(e.coarse_volume_outside_full, 1.0);
  }
  ConsistencyReport again;
  ASSERT_TRUE(hierarchy->ComputeConsistencyReport(2, OptimizerOptions(), &again).ok());
  EXPECT_EQ(again.mean_full_mass_outside_coarse,
            report.mean_full_mass_outside_coarse);  // fixed seed
  EXPECT_EQ(again.mean_coarse_volume_outside_full, report.mean_coarse_volume_outside_full);
  EXPECT_NEAR(report.full_chi2, BatchChi2(graph), 1e-6 * BatchChi2(graph));
  // The coarse side is linearized at the coarse level's optimum (a copy optimized from the
  // hierarchy's estimate).
  EXPECT_LE(report.coarse_chi2, report.coarse_chi2_at_estimate);
  PoseGraph coarse = hierarchy->level(2);
  OptimizerSummary summary;
  ASSERT_TRUE(Optimize(&coarse, OptimizerOptions(), &summary).ok());
  EXPECT_NEAR(report.coarse_chi2, summary.final_chi2, 1e-6 * summary.final_chi2 + 1e-9);
}

TEST(HierarchyRefine, RefineAroundImprovesTheRegionAndHoldsRepresentatives) {
  // A chain whose estimates are bent away from exact odometry: refining around 7 (radius 3)
  // lowers the chi2 of the region and leaves representatives (0, 3, 6, ...) where they are.
  PoseGraph graph = Chain(15);
  std::mt19937 rng(3);
  for (const Vertex& v : std::vector<Vertex>(graph.vertices())) {
    double p[3] = {v.estimate[0], v.estimate[1] + Uniform(&rng, -0.2, 0.2), v.estimate[2]};
    ASSERT_TRUE(graph.SetEstimate(v.id, p).ok());
  }
  HierarchyOptions options;
  options.levels = 2;
  auto hierarchy = MakeHierarchy(VertexKind::kSE2, options);
  ASSERT_TRUE(hierarchy->Build(graph, nullptr).ok());
  double before = 0.0, after = 0.0;
  ASSERT_TRUE(ComputeChi2(hierarchy->level(0), &before).ok());
  const std::array<double, 3> rep6 = {hierarchy->NodeEstimate(1, 6)[0],
                                      hierarchy->NodeEstimate(1, 6)[1],
                                      hierarchy->NodeEstimate(1, 6)[2]};
  HierarchyStepStats stats;
  ASSERT_TRUE(hierarchy->RefineAround(7, 3, &stats).ok());
  ASSERT_TRUE(ComputeChi2(hierarchy->level(0), &after).ok());
  EXPECT_LT(after, before);
  EXPECT_GT(stats.refined_vertices, 0);
  for (int i = 0; i < 3; ++i) EXPECT_EQ(hierarchy->NodeEstimate(0, 6)[i], rep6[i]);
}

// A garage (SE3, 600 poses) with a planar robot's information, as in cubicle: odometry z 4e6 and
// roll/pitch 1e6 against x, y 100 and yaw 6.25, loop closures with almost no z (0.0425) and
// rotation 400. The hierarchy's rigid group moves carry the coarse levels' loosely determined
// yaw into whole groups and break the stiff edges between them; `stiff` false keeps the
// simulator's own (isotropic) information.
PoseGraph PlanarRobotGarage(bool stiff) {
  SimulationOptions options;
  options.world = World::kGarage;
  options.pose_count = 600;
  options.seed = 1;
  options.translation_sigma = 0.01;
  options.rotation_sigma = 0.002;
  const PoseGraph simulated = Simulated(options);
  if (!stiff) return simulated;
  PoseGraph graph(&BuiltinRegistry());
  for (const Vertex& vertex : simulated.vertices()) EXPECT_TRUE(graph.AddVertex(vertex).ok());
  for (Factor factor : simulated.factors()) {
    const bool odometry = std::abs(factor.vertices[1] - factor.vertices[0]) == 1;
    Eigen::Matrix<double, 6, 1> diagonal;
    if (odometry) {
      diagonal << 100, 100, 4e6, 1e6, 1e6, 6.25;
    } else {
      diagonal << 44.4, 44.4, 0.0425, 400, 400, 400;
    }
    factor.information = diagonal.asDiagonal();
    EXPECT_TRUE(graph.AddFactor(std::move(factor)).ok());
  }
  return graph;
}

// Before the check, the batch solve returned the top-down result however much worse than its
// input (cubicle: chi2 9.67e6 -> 7.37e7 from the file's guess, 33,209 -> 2.1e6 from chordal).
TEST(HierarchicalSolve, DiscardsATopDownResultWorseThanItsInput) {
  const PoseGraph input = PlanarRobotGarage(/*stiff=*/true);
  double input_chi2 = 0.0;
  ASSERT_TRUE(ComputeChi2(input, &input_chi2).ok());

  PoseGraph top_down_only = input;
  OptimizerSummary summary;
  internal::HierarchicalSolveReport report;
  ASSERT_TRUE(internal::SolveHierarchical(OptimizerOptions::FromEstimates(), false, &top_down_only,
                                          &summary, &report)
                  .ok());
  EXPECT_FALSE(report.top_down_kept);
  EXPECT_GT(report.top_down_chi2, 2.0 * input_chi2);
  EXPECT_EQ(summary.termination, "HIERARCHY_TOP_DOWN_DISCARDED");
  EXPECT_FALSE(summary.converged);
  EXPECT_DOUBLE_EQ(summary.initial_chi2, input_chi2);
  EXPECT_DOUBLE_EQ(summary.final_chi2, input_chi2);
  for (size_t v = 0; v < input.vertices().size(); ++v) {
    EXPECT_EQ(top_down_only.vertices()[v].estimate, input.vertices()[v].estimate);
  }

  PoseGraph with_final_pass = input;
  ASSERT_TRUE(internal::SolveHierarchical(OptimizerOptions::FromEstimates(), true, &with_final_pass,
                                          &summary, &report)
                  .ok());
  EXPECT_FALSE(report.top_down_kept);
  EXPECT_TRUE(summary.converged) << summary.termination;
  PoseGraph plain = input;
  OptimizerSummary plain_summary;
  ASSERT_TRUE(Optimize(&plain, OptimizerOptions::FromEstimates(), &plain_summary).ok());
  EXPECT_NEAR(summary.final_chi2, plain_summary.final_chi2, 1e-9 * plain_summary.final_chi2);
}

TEST(HierarchicalSolve, KeepsATopDownResultBetterThanItsInput) {
  PoseGraph graph = PlanarRobotGarage(/*stiff=*/false);
  double input_chi2 = 0.0;
  ASSERT_TRUE(ComputeChi2(graph, &input_chi2).ok());
  OptimizerSummary summary;
  internal::HierarchicalSolveReport report;
  ASSERT_TRUE(internal::SolveHierarchical(OptimizerOptions::FromEstimates(), false, &graph,
                                          &summary, &report)
                  .ok());
  EXPECT_TRUE(report.top_down_kept);
  EXPECT_EQ(summary.termination, "HIERARCHY_TOP_DOWN");
  EXPECT_LT(report.top_down_chi2, 0.01 * input_chi2);
  EXPECT_NEAR(summary.final_chi2, report.top_down_chi2, 1e-12 * report.top_down_chi2);
  EXPECT_EQ(report.levels.rfind("3 levels: 600 / ", 0), 0u) << report.levels;
}

// The hierarchy groups poses: a landmark graph is refused, by the batch solve and by Build.
TEST(HierarchyBadInput, LandmarksAreRefused) {
  PoseGraph graph(&BuiltinRegistry());
  ASSERT_TRUE(
      testing::ReadsInto("VERTEX_SE2 0 0 0 0\nVERTEX_SE2 1 1 0 0\nVERTEX_XY 5 1 1\n"
                         "EDGE_SE2 0 1 1 0 0 1 0 0 1 0 1\nEDGE_SE2_XY 0 5 1 1 1 0 1\n",
                         &graph));
  OptimizerSummary summary;
  internal::HierarchicalSolveReport report;
  const Status batch =
      internal::SolveHierarchical(OptimizerOptions(), true, &graph, &summary, &report);
  testing::ExpectError(
      batch, Status::Code::kFailedPrecondition,
      "--solver=hierarchical needs pose vertices (VERTEX_SE2, VERTEX_SE3:QUAT), vertex 5 "
      "is VERTEX_XY");
  std::unique_ptr<PoseHierarchy> hierarchy = MakeHierarchy(VertexKind::kSE2);
  const Status build = hierarchy->Build(graph, nullptr);
  EXPECT_FALSE(build.ok());
  EXPECT_NE(build.message().find("vertex 5 is XY, the hierarchy is SE2"), std::string::npos)
      << build.message();
}

TEST(HierarchyBadInput, IsAStatus) {
  std::unique_ptr<PoseHierarchy> hierarchy;
  HierarchyOptions bad;
  bad.levels = 0;
  EXPECT_EQ(PoseHierarchy::Create(bad, VertexKind::kSE2, &BuiltinRegistry(), &hierarchy).code(),
            Status::Code::kInvalidArgument);
  FactorRegistry empty;
  const Status no_tags =
      PoseHierarchy::Create(HierarchyOptions(), VertexKind::kSE2, &empty, &hierarchy);
  testing::ExpectError(no_tags, Status::Code::kInvalidArgument, "EDGE_SE2");
  EXPECT_FALSE(
      PoseHierarchy::Create(HierarchyOptions(), VertexKind::kSE2, nullptr, &hierarchy).ok());

  hierarchy = MakeHierarchy(VertexKind::kSE2);
  const double pose[3] = {0, 0, 0};
  const double nan_pose[3] = {0, std::nan(""), 0};
  ASSERT_TRUE(hierarchy->AddVertex(0, pose).ok());
  EXPECT_FALSE(hierarchy->AddVertex(0, pose).ok());      // duplicate id
  EXPECT_FALSE(hierarchy->AddVertex(1, nan_pose).ok());  // non-finite
  EXPECT_FALSE(hierarchy->AddVertex(1, nullptr).ok());
  EXPECT_FALSE(hierarchy->AddFactor(Se2Edge(0, 5, 1, 0, 0)).ok());  // unknown vertex
  Factor unknown = Se2Edge(0, 0, 1, 0, 0);
  unknown.tag = "EDGE_NOPE";
  EXPECT_FALSE(hierarchy->AddFactor(unknown).ok());
  EXPECT_EQ(hierarchy->RefineAround(0, 2, nullptr).code(),
            Status::Code::kFailedPrecondition);  // queued
  ASSERT_TRUE(hierarchy->Update(nullptr).ok());
  EXPECT_EQ(hierarchy->RefineAround(9, 2, nullptr).code(), Status::Code::kNotFound);
  EXPECT_EQ(hierarchy->Build(Chain(3), nullptr).code(),
            Status::Code::kFailedPrecondition);  // not empty
  ConsistencyReport report;
  EXPECT_EQ(hierarchy->ComputeConsistencyReport(0, OptimizerOptions(), &report).code(),
            Status::Code::kInvalidArgument);
  EXPECT_EQ(hierarchy->SetNodePose(7, 0, pose).code(), Status::Code::kInvalidArgument);
  EXPECT_EQ(hierarchy->SetNodePose(1, 5, pose).code(), Status::Code::kNotFound);
  std::vector<VertexCovariance> covariances;
  EXPECT_FALSE(hierarchy->ComputeLevelCovariances(-1, {}, &covariances).ok());

  auto se3 = MakeHierarchy(VertexKind::kSE3);
  EXPECT_EQ(se3->Build(Chain(3), nullptr).code(), Status::Code::kInvalidArgument);  // SE2 input
}

}  // namespace
}  // namespace cairn::testing
