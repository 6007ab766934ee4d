// The loop closures' pairwise consistency (loop_closure_consistency.h) and the solve that keeps
// the consistent ones (consistent_optimization.h), on simulated graphs with planted wrong loop
// closures against the optimum without them.
#include "cairn/solvers/consistent_optimization.h"

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "cairn/core/pose.h"
#include "cairn/factors/graph_builders.h"
#include "cairn/solvers/loop_closure_consistency.h"
#include "cairn/solvers/optimizer.h"
#include "gtest/gtest.h"
#include "landmark_test_util.h"
#include "robust_solver_test_util.h"
#include "simulation_test_util.h"

namespace cairn {
namespace {

using testing::Planted;
using testing::PlantedGraph;
using testing::PositionRms;

bool Contains(const std::vector<size_t>& list, size_t f) {
  return std::find(list.begin(), list.end(), f) != list.end();
}

// The graph's loop closures, counted from its factors: relative poses between non-consecutive
// ids (the simulator's closures).
std::vector<size_t> LoopClosuresOf(const PoseGraph& graph) {
  std::vector<size_t> closures;
  for (size_t f = 0; f < graph.factors().size(); ++f) {
    const Factor& factor = graph.factors()[f];
    const int64_t gap = factor.vertices.size() == 2 ? factor.vertices[1] - factor.vertices[0] : 1;
    if (gap > 1 || gap < -1) closures.push_back(f);
  }
  return closures;
}

// Every loop closure of `graph` stands in exactly one of the report's four lists.
void ExpectEachClosureInOneList(const PoseGraph& graph, const ConsistencyReport& report) {
  std::vector<size_t> all;
  for (const auto* list :
       {&report.supported, &report.unsupported, &report.rejected, &report.unchecked})
    all.insert(all.end(), list->begin(), list->end());
  std::sort(all.begin(), all.end());
  EXPECT_EQ(all, LoopClosuresOf(graph));
}

// Half the loop closures wrong (random pose pairs): none of them is supported by the others,
// and most true ones are; every closure lands in exactly one list.
TEST(LoopClosureConsistencyTest, NoPlantedOutlierIsSupported) {
  for (World world : {World::kManhattan, World::kSphere}) {
    SCOPED_TRACE(WorldName(world));
    const Planted planted = PlantedGraph(world, 400, 0.5, 2);
    ASSERT_FALSE(planted.outliers.empty());
    ConsistencyReport report;
    ASSERT_TRUE(CheckLoopClosureConsistency(planted.graph, ConsistencyOptions(), &report).ok());
    EXPECT_GT(report.pairs, 0);
    EXPECT_GT(report.inconsistent_pairs, 0);
    for (size_t f : planted.outliers) EXPECT_FALSE(Contains(report.supported, f)) << f;
    const size_t true_closures = LoopClosuresOf(planted.graph).size() - planted.outliers.size();
    EXPECT_GE(report.supported.size(), 0.5 * true_closures);
    ExpectEachClosureInOneList(planted.graph, report);
  }
}

// Without outliers the cycle test's rare false alarms (p = 0.9999 per pair) reject almost
// nothing, and most closures are supported (the others have too few neighbours within the
// window; measured 75% and more here).
TEST(LoopClosureConsistencyTest, TrueClosuresSupportEachOther) {
  for (World world : {World::kManhattan, World::kSphere}) {
    SCOPED_TRACE(WorldName(world));
    const Planted planted = PlantedGraph(world, 300, 0.0, 3);
    ConsistencyReport report;
    ASSERT_TRUE(CheckLoopClosureConsistency(planted.graph, ConsistencyOptions(), &report).ok());
    ExpectEachClosureInOneList(planted.graph, report);
    const size_t closures = LoopClosuresOf(planted.graph).size();
    ASSERT_GT(closures, 20u);
    EXPECT_LE(report.rejected.size(), 0.02 * closures);
    EXPECT_GE(report.supported.size(), 0.6 * closures);
  }
}

// The solve reaches the optimum without the outliers (the 5 cm), rejecting every planted
// one and keeping at least 95% of the true closures.
TEST(ConsistentOptimizationTest, RejectsThePlantedOutliersAndReachesTheCleanOptimum) {
  for (World world : {World::kManhattan, World::kSphere}) {
    SCOPED_TRACE(WorldName(world));
    Planted planted = PlantedGraph(world, 400, 0.5, 2);
    ASSERT_FALSE(planted.outliers.empty());
    PoseGraph clean = planted.without;
    OptimizerSummary clean_summary;
    ASSERT_TRUE(Optimize(&clean, OptimizerOptions(), &clean_summary).ok());

    ConsistentOptimizationSummary summary;
    ASSERT_TRUE(
        OptimizeRejectingInconsistent(&planted.graph, ConsistentOptimizationOptions(), &summary)
            .ok());
    for (size_t f : planted.outliers) EXPECT_TRUE(Contains(summary.rejected, f)) << f;
    const size_t true_closures =
        summary.kept.size() + summary.rejected.size() - planted.outliers.size();
    EXPECT_GE(summary.kept.size(), 0.95 * true_closures);
    EXPECT_LT(PositionRms(planted.graph, clean), 0.05);
    // kept_chi2: the chi2 of every factor but the rejected closures, at the result.
    PoseGraph kept(&testing::BuiltinRegistry());
    for (const Vertex& vertex : planted.graph.vertices()) ASSERT_TRUE(kept.AddVertex(vertex).ok());
    for (size_t f = 0; f < planted.graph.factors().size(); ++f) {
      if (Contains(summary.rejected, f)) continue;
      ASSERT_TRUE(kept.AddFactor(planted.graph.factors()[f]).ok());
    }
    double kept_chi2 = 0.0;
    ASSERT_TRUE(ComputeChi2(kept, &kept_chi2).ok());
    EXPECT_NEAR(summary.kept_chi2, kept_chi2, 1e-9 * kept_chi2);
  }
}

// pairwise_only: the supported closures are kept, every other one left out, and solved once:
// the result is the optimum of the graph without the others.
TEST(ConsistentOptimizationTest, PairwiseOnlyKeepsTheSupportedClosuresAndSolvesThem) {
  Planted planted = PlantedGraph(World::kManhattan, 400, 0.3, 2);
  const PoseGraph before = planted.graph;
  ConsistentOptimizationOptions options;
  options.pairwise_only = true;
  ConsistentOptimizationSummary summary;
  ASSERT_TRUE(OptimizeRejectingInconsistent(&planted.graph, options, &summary).ok());
  EXPECT_TRUE(summary.converged);
  EXPECT_EQ(summary.rounds, 0);
  EXPECT_EQ(summary.kept, summary.consistency.supported);
  EXPECT_EQ(summary.kept.size() + summary.rejected.size(), LoopClosuresOf(planted.graph).size());
  // No planted closure is supported (random pose pairs: nothing near them agrees); of the true
  // ones, those with agreeing neighbours (here about 70%).
  for (size_t f : planted.outliers) EXPECT_TRUE(Contains(summary.rejected, f)) << f;
  const size_t true_closures = LoopClosuresOf(planted.graph).size() - planted.outliers.size();
  EXPECT_GE(summary.kept.size(), 0.5 * true_closures);
  // The optimum of the graph without the rejected closures, from the same default guess.
  PoseGraph kept(&testing::BuiltinRegistry());
  for (const Vertex& vertex : before.vertices()) ASSERT_TRUE(kept.AddVertex(vertex).ok());
  for (size_t f = 0; f < planted.graph.factors().size(); ++f) {
    if (!Contains(summary.rejected, f)) {
      ASSERT_TRUE(kept.AddFactor(planted.graph.factors()[f]).ok());
    }
  }
  OptimizerSummary kept_summary;
  ASSERT_TRUE(Optimize(&kept, OptimizerOptions(), &kept_summary).ok());
  EXPECT_NEAR(summary.kept_chi2, kept_summary.final_chi2, 1e-6 * kept_summary.final_chi2);
}

// Groups of wrong closures between two aliased places (PlantOutlierLoopClosures' min_group)
// support each other, so the pairwise check keeps them; the cluster test against the map the
// others make rejects them, and the solve ends at the optimum without them.
TEST(ConsistentOptimizationTest, RejectsGroupsOfMutuallyConsistentWrongClosures) {
  Planted planted = PlantedGraph(World::kManhattan, 400, 0.0, 2);
  OutlierOptions groups;
  groups.count = 40;
  groups.min_group = 5;
  groups.max_group = 8;
  groups.seed = 3;
  std::vector<size_t> outliers;
  ASSERT_TRUE(PlantOutlierLoopClosures(groups, &planted.graph, &outliers).ok());
  ASSERT_EQ(outliers.size(), 40u);
  PoseGraph clean = planted.without;
  OptimizerSummary clean_summary;
  ASSERT_TRUE(Optimize(&clean, OptimizerOptions(), &clean_summary).ok());

  ConsistencyReport report;
  ASSERT_TRUE(CheckLoopClosureConsistency(planted.graph, ConsistencyOptions(), &report).ok());
  size_t supported_outliers = 0;
  for (size_t f : outliers) supported_outliers += Contains(report.supported, f);
  EXPECT_GT(supported_outliers, 20u);  // the pairwise check alone keeps most of them

  ConsistentOptimizationSummary summary;
  ASSERT_TRUE(
      OptimizeRejectingInconsistent(&planted.graph, ConsistentOptimizationOptions(), &summary)
          .ok());
  for (size_t f : outliers) EXPECT_TRUE(Contains(summary.rejected, f)) << f;
  EXPECT_GT(summary.dropped_clusters_closures, 0u);
  EXPECT_LT(PositionRms(planted.graph, clean), 0.05);
}

// Landmark observations are trusted, not judged: none is rejected, and the result is the plain
// optimum of the committed landmark graphs.
TEST(ConsistentOptimizationTest, TrustsLandmarkObservations) {
  for (const testing::LandmarkFile& file : testing::LandmarkFiles()) {
    SCOPED_TRACE(file.name);
    PoseGraph graph(&testing::BuiltinRegistry());
    ASSERT_TRUE(testing::ReadLandmarkFile(file, &graph));
    PoseGraph plain = graph;
    OptimizerSummary plain_summary;
    ASSERT_TRUE(Optimize(&plain, OptimizerOptions(), &plain_summary).ok());
    ConsistentOptimizationSummary summary;
    ASSERT_TRUE(
        OptimizeRejectingInconsistent(&graph, ConsistentOptimizationOptions(), &summary).ok());
    for (size_t f : summary.consistency.unchecked)
      EXPECT_EQ(graph.factors()[f].tag, file.odometry_tag) << f;
    EXPECT_TRUE(summary.rejected.empty());
    EXPECT_NEAR(summary.final_chi2, plain_summary.final_chi2, 1e-6 * plain_summary.final_chi2);
  }
}

// Two sessions (no odometry between them) joined only by loop closures, the second one's guess
// far off: those closures are the only ties between the kept factors' components, so no gate
// can judge them; they are kept, and the result is the plain optimum.
TEST(ConsistentOptimizationTest, KeepsTheOnlyTiesBetweenSessions) {
  const Planted planted = PlantedGraph(World::kManhattan, 300, 0.0, 5);
  PoseGraph graph(&testing::BuiltinRegistry());
  for (Vertex vertex : planted.graph.vertices()) {
    if (vertex.id >= 150) {
      vertex.estimate[0] += 30.0;
      vertex.estimate[1] -= 20.0;
    }
    ASSERT_TRUE(graph.AddVertex(vertex).ok());
  }
  size_t crossing = 0;
  for (const Factor& factor : planted.graph.factors()) {
    const bool cut = factor.vertices.size() == 2 &&
                     std::min(factor.vertices[0], factor.vertices[1]) == 149 &&
                     std::max(factor.vertices[0], factor.vertices[1]) == 150;
    if (cut) continue;
    crossing +=
        factor.vertices.size() == 2 && (factor.vertices[0] < 150) != (factor.vertices[1] < 150);
    ASSERT_TRUE(graph.AddFactor(factor).ok());
  }
  ASSERT_GT(crossing, 0u);
  PoseGraph plain = graph;
  OptimizerSummary plain_summary;
  ASSERT_TRUE(Optimize(&plain, OptimizerOptions(), &plain_summary).ok());
  // Nothing supported (so the first solve holds the odometry alone: two components), the
  // solves from the offset guess.
  ConsistentOptimizationOptions options;
  options.consistency.min_support = 1000;
  options.solve = OptimizerOptions::FromEstimates();
  ConsistentOptimizationSummary summary;
  ASSERT_TRUE(OptimizeRejectingInconsistent(&graph, options, &summary).ok());
  EXPECT_TRUE(summary.consistency.supported.empty());
  EXPECT_TRUE(summary.rejected.empty());
  EXPECT_NEAR(summary.final_chi2, plain_summary.final_chi2, 1e-6 * plain_summary.final_chi2);
  EXPECT_LT(PositionRms(graph, plain), 1e-4);
}

// The pairwise check alone keeps the only ties too: nothing supported, the two sessions are
// joined by the closures between them, the others rejected.
TEST(ConsistentOptimizationTest, PairwiseOnlyKeepsTheOnlyTiesBetweenSessions) {
  const Planted planted = PlantedGraph(World::kManhattan, 300, 0.0, 5);
  PoseGraph graph(&testing::BuiltinRegistry());
  for (Vertex vertex : planted.graph.vertices()) {
    if (vertex.id >= 150) vertex.estimate[0] += 30.0;
    ASSERT_TRUE(graph.AddVertex(vertex).ok());
  }
  std::vector<size_t> crossing;
  for (const Factor& factor : planted.graph.factors()) {
    const VertexId low = std::min(factor.vertices[0], factor.vertices.back());
    const VertexId high = std::max(factor.vertices[0], factor.vertices.back());
    if (low == 149 && high == 150) continue;  // the odometry between the sessions
    if (low < 150 && high >= 150) crossing.push_back(graph.factors().size());
    ASSERT_TRUE(graph.AddFactor(factor).ok());
  }
  ASSERT_FALSE(crossing.empty());
  ConsistentOptimizationOptions options;
  options.pairwise_only = true;
  options.consistency.min_support = 1000;
  options.solve = OptimizerOptions::FromEstimates();
  ConsistentOptimizationSummary summary;
  ASSERT_TRUE(OptimizeRejectingInconsistent(&graph, options, &summary).ok());
  EXPECT_TRUE(summary.consistency.supported.empty());
  std::vector<size_t> expected;
  for (size_t f : crossing) {
    if (!Contains(summary.consistency.rejected, f)) expected.push_back(f);
  }
  if (expected.empty()) expected = crossing;
  EXPECT_EQ(summary.kept, expected);
  EXPECT_EQ(summary.rounds, 1);
  // Joined: the second session moved back by about the 30 m it was offset.
  PoseGraph plain = planted.graph;
  OptimizerSummary plain_summary;
  ASSERT_TRUE(Optimize(&plain, OptimizerOptions(), &plain_summary).ok());
  EXPECT_LT(PositionRms(graph, plain), 1.0);
}

// Without odometry between consecutive ids nothing is trusted to judge the closures against:
// a FailedPrecondition saying so, the graph untouched.
TEST(ConsistentOptimizationTest, NoOdometryChainIsAClearError) {
  PoseGraph graph(&testing::BuiltinRegistry());
  ASSERT_TRUE(
      testing::ReadsInto("VERTEX_SE2 0 0 0 0\nVERTEX_SE2 2 1 0 0\nVERTEX_SE2 4 2 0 0\n"
                         "EDGE_SE2 0 2 1 0 0 1 0 0 1 0 1\n"
                         "EDGE_SE2 2 4 1 0 0 1 0 0 1 0 1\n",
                         &graph));
  const PoseGraph before = graph;
  ConsistentOptimizationSummary summary;
  const Status status =
      OptimizeRejectingInconsistent(&graph, ConsistentOptimizationOptions(), &summary);
  EXPECT_EQ(status.code(), Status::Code::kFailedPrecondition);
  EXPECT_NE(status.message().find("no odometry"), std::string::npos) << status.ToString();
  for (size_t v = 0; v < before.vertices().size(); ++v)
    EXPECT_EQ(graph.vertices()[v].estimate, before.vertices()[v].estimate);
}

// A straight SE2 corridor of `closures` + 2 poses: stiff exact odometry, exact closures i -> i+2
// of unit information, and one more closure 0.4 * n -> 0.4 * n + 3 whose x is off by sqrt(33),
// so its chi2 stays 33 at any optimum (the odometry does not give): the closure's index is
// `*offset_closure`.
PoseGraph CorridorWithOneOffsetClosure(int closures, size_t* offset_closure) {
  PoseGraph graph(&testing::BuiltinRegistry());
  const int poses = closures + 2;
  for (int i = 0; i < poses; ++i) EXPECT_TRUE(AddPose(&graph, i, SE2(i, 0, 0)).ok());
  const Eigen::Matrix3d stiff = 1e8 * Eigen::Matrix3d::Identity();
  const Eigen::Matrix3d unit = Eigen::Matrix3d::Identity();
  for (int i = 0; i + 1 < poses; ++i)
    EXPECT_TRUE(AddRelativePose(&graph, i, i + 1, SE2(1, 0, 0), stiff).ok());
  for (int i = 0; i + 2 < poses; ++i)
    EXPECT_TRUE(AddRelativePose(&graph, i, i + 2, SE2(2, 0, 0), unit).ok());
  const int from = 2 * closures / 5;
  *offset_closure = graph.factors().size();
  EXPECT_TRUE(AddRelativePose(&graph, from, from + 3, SE2(3 + std::sqrt(33.0), 0, 0), unit).ok());
  return graph;
}

// The last verdict is family-wise (step 6): a closure of chi2 33 (3 dof) is above the quantile of
// tail 1e-4 / 21 (27.4) among 21 closures, below that of 1e-4 / 1001 (35.4) among 1001, and above
// the per-closure rule's (21.1) in both; the map gate admits nothing here (its threshold is
// scaled by the kept factors' variance of unit weight, about 0 with exact data): dropped in the
// small graph, kept in the large one.
TEST(ConsistentOptimizationTest, TheChi2RuleIsFamilyWise) {
  for (const int closures : {20, 1000}) {
    SCOPED_TRACE(std::to_string(closures) + " exact closures");
    size_t offset = 0;
    PoseGraph graph = CorridorWithOneOffsetClosure(closures, &offset);
    ConsistentOptimizationSummary summary;
    ASSERT_TRUE(
        OptimizeRejectingInconsistent(&graph, ConsistentOptimizationOptions(), &summary).ok());
    std::vector<double> chi2;
    ASSERT_TRUE(ComputeFactorChi2s(graph, &chi2).ok());
    EXPECT_NEAR(chi2[offset], 33.0, 0.1);
    EXPECT_EQ(summary.kept.size() + summary.rejected.size(), static_cast<size_t>(closures + 1));
    EXPECT_TRUE(summary.converged);
    if (closures == 20) {
      EXPECT_EQ(summary.rejected, std::vector<size_t>{offset});
    } else {
      EXPECT_TRUE(summary.rejected.empty());
      EXPECT_TRUE(Contains(summary.kept, offset));
    }
  }
}

// Without outliers every closure is kept and the result is the plain optimum.
TEST(ConsistentOptimizationTest, KeepsEveryClosureWithoutOutliers) {
  testing::ExpectKeepsEveryClosureWithoutOutliers(&OptimizeRejectingInconsistent);
}

TEST(ConsistentOptimizationTest, RefusesBadOptionsAndEmptyGraphsWithoutTouchingTheGraph) {
  using Options = ConsistentOptimizationOptions;
  testing::ExpectRefusesBadOptionsAndEmptyGraphs<Options, ConsistentOptimizationSummary>(
      &OptimizeRejectingInconsistent,
      {
          {"probability 1", [](Options* o) { o->consistency.inlier_probability = 1.0; }},
          {"window 0", [](Options* o) { o->consistency.window = 0; }},
          {"window 1001", [](Options* o) { o->consistency.window = 1001; }},
          {"bad solve", [](Options* o) { o->solve.max_iterations = -1; }},
          {"no neighbours", [](Options* o) { o->consistency.max_neighbours = 0; }},
          {"no support", [](Options* o) { o->consistency.min_support = 0; }},
          {"admit 0", [](Options* o) { o->admit_probability = 0.0; }},
          {"map NaN", [](Options* o) { o->map_probability = std::nan(""); }},
          {"negative checks", [](Options* o) { o->max_map_checks = -1; }},
          {"negative rounds", [](Options* o) { o->max_rounds = -1; }},
          {"negative cluster size", [](Options* o) { o->max_cluster_check = -1; }},
          {"negative passes", [](Options* o) { o->max_cluster_passes = -1; }},
      });
}

}  // namespace
}  // namespace cairn
