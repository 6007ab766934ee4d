// The loop closures' pairwise consistency (loop_closure_consistency.h) and the solve that keeps
// the consistent ones (consistent_optimization.h), on simulated graphs with planted wrong loop
// closures against the optimum without them.
#include "cairn/solvers/consistent_optimization.h"

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "cairn/solvers/loop_closure_consistency.h"
#include "cairn/solvers/optimizer.h"
#include "gtest/gtest.h"
#include "simulation_test_util.h"

namespace cairn {
namespace {

using testing::Planted;
using testing::PlantedGraph;
using testing::PositionRms;

bool Contains(const std::vector<size_t>& list, size_t f) {
  return std::find(list.begin(), list.end(), f) != list.end();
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
    const size_t closures = report.supported.size() + report.unsupported.size() +
                            report.rejected.size() + report.unchecked.size();
    const size_t true_closures = closures - planted.outliers.size();
    EXPECT_GE(report.supported.size(), 0.5 * true_closures);
    std::vector<size_t> all;
    for (const auto* list :
         {&report.supported, &report.unsupported, &report.rejected, &report.unchecked})
      all.insert(all.end(), list->begin(), list->end());
    std::sort(all.begin(), all.end());
    EXPECT_TRUE(std::adjacent_find(all.begin(), all.end()) == all.end());
    for (size_t f : planted.outliers) EXPECT_TRUE(std::binary_search(all.begin(), all.end(), f));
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
    const size_t closures = report.supported.size() + report.unsupported.size() +
                            report.rejected.size() + report.unchecked.size();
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
    EXPECT_LE(summary.kept_chi2, summary.final_chi2);
    EXPECT_GT(summary.iterations, 0);
  }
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

// Without outliers every closure is kept and the result is the plain optimum.
TEST(ConsistentOptimizationTest, KeepsEveryClosureWithoutOutliers) {
  Planted planted = PlantedGraph(World::kManhattan, 300, 0.0, 5);
  PoseGraph plain = planted.graph;
  OptimizerSummary plain_summary;
  ASSERT_TRUE(Optimize(&plain, OptimizerOptions(), &plain_summary).ok());
  ConsistentOptimizationSummary summary;
  ASSERT_TRUE(
      OptimizeRejectingInconsistent(&planted.graph, ConsistentOptimizationOptions(), &summary)
          .ok());
  EXPECT_TRUE(summary.rejected.empty());
  EXPECT_FALSE(summary.kept.empty());
  EXPECT_NEAR(summary.final_chi2, plain_summary.final_chi2, 1e-6 * plain_summary.final_chi2);
}

TEST(ConsistentOptimizationTest, RefusesBadOptionsAndEmptyGraphsWithoutTouchingTheGraph) {
  Planted planted = PlantedGraph(World::kManhattan, 50, 0.2, 1);
  const PoseGraph before = planted.graph;
  const struct {
    const char* name;
    void (*change)(ConsistentOptimizationOptions*);
  } cases[] = {
      {"probability 1",
       [](ConsistentOptimizationOptions* o) { o->consistency.inlier_probability = 1.0; }},
      {"window 0", [](ConsistentOptimizationOptions* o) { o->consistency.window = 0; }},
      {"no neighbours",
       [](ConsistentOptimizationOptions* o) { o->consistency.max_neighbours = 0; }},
      {"no support", [](ConsistentOptimizationOptions* o) { o->consistency.min_support = 0; }},
      {"admit 0", [](ConsistentOptimizationOptions* o) { o->admit_probability = 0.0; }},
      {"map NaN", [](ConsistentOptimizationOptions* o) { o->map_probability = std::nan(""); }},
      {"negative checks", [](ConsistentOptimizationOptions* o) { o->max_map_checks = -1; }},
      {"negative rounds", [](ConsistentOptimizationOptions* o) { o->max_rounds = -1; }},
      {"negative cluster size",
       [](ConsistentOptimizationOptions* o) { o->max_cluster_check = -1; }},
      {"negative passes", [](ConsistentOptimizationOptions* o) { o->max_cluster_passes = -1; }},
  };
  for (const auto& c : cases) {
    SCOPED_TRACE(c.name);
    ConsistentOptimizationOptions options;
    c.change(&options);
    ConsistentOptimizationSummary summary;
    const Status status = OptimizeRejectingInconsistent(&planted.graph, options, &summary);
    EXPECT_EQ(status.code(), Status::Code::kInvalidArgument) << status.ToString();
    for (size_t v = 0; v < before.vertices().size(); ++v)
      EXPECT_EQ(planted.graph.vertices()[v].estimate, before.vertices()[v].estimate);
  }
  PoseGraph empty(&testing::BuiltinRegistry());
  ConsistentOptimizationSummary summary;
  EXPECT_EQ(OptimizeRejectingInconsistent(&empty, ConsistentOptimizationOptions(), &summary).code(),
            Status::Code::kFailedPrecondition);
}

}  // namespace
}  // namespace cairn
