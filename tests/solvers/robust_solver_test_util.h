// Checks every robust solver of solvers/ meets (OptimizeGnc, OptimizeRejectingInconsistent):
// Status Solve(PoseGraph*, const Options&, Summary*), Summary with `kept` and `rejected`.
#ifndef CAIRN_TESTS_SOLVERS_ROBUST_SOLVER_TEST_UTIL_H_
#define CAIRN_TESTS_SOLVERS_ROBUST_SOLVER_TEST_UTIL_H_

#include <functional>
#include <utility>
#include <vector>

#include "cairn/solvers/optimizer.h"
#include "gtest/gtest.h"
#include "simulation_test_util.h"

namespace cairn::testing {

template <typename Options, typename Summary>
using RobustSolver = Status (*)(PoseGraph*, const Options&, Summary*);

// Without outliers nothing is rejected and the result is the plain optimum (1e-6).
template <typename Options, typename Summary>
void ExpectKeepsEveryClosureWithoutOutliers(RobustSolver<Options, Summary> solve) {
  Planted planted = PlantedGraph(World::kManhattan, 300, 0.0, 5);
  PoseGraph plain = planted.graph;
  OptimizerSummary plain_summary;
  ASSERT_TRUE(Optimize(&plain, OptimizerOptions(), &plain_summary).ok());
  Summary summary;
  ASSERT_TRUE(solve(&planted.graph, Options(), &summary).ok());
  EXPECT_TRUE(summary.rejected.empty());
  EXPECT_FALSE(summary.kept.empty());
  EXPECT_NEAR(summary.final_chi2, plain_summary.final_chi2, 1e-6 * plain_summary.final_chi2);
}

// Each named change of the default options is refused (InvalidArgument) with the graph's
// estimates untouched, and a graph without factors is refused (FailedPrecondition).
template <typename Options, typename Summary>
void ExpectRefusesBadOptionsAndEmptyGraphs(
    RobustSolver<Options, Summary> solve,
    const std::vector<std::pair<const char*, std::function<void(Options*)>>>& changes) {
  Planted planted = PlantedGraph(World::kManhattan, 50, 0.2, 1);
  const PoseGraph before = planted.graph;
  for (const auto& [name, change] : changes) {
    SCOPED_TRACE(name);
    Options options;
    change(&options);
    Summary summary;
    const Status status = solve(&planted.graph, options, &summary);
    EXPECT_EQ(status.code(), Status::Code::kInvalidArgument) << status.ToString();
    for (size_t v = 0; v < before.vertices().size(); ++v)
      EXPECT_EQ(planted.graph.vertices()[v].estimate, before.vertices()[v].estimate);
  }
  PoseGraph empty(&BuiltinRegistry());
  Summary summary;
  EXPECT_EQ(solve(&empty, Options(), &summary).code(), Status::Code::kFailedPrecondition);
}

}  // namespace cairn::testing

#endif  // CAIRN_TESTS_SOLVERS_ROBUST_SOLVER_TEST_UTIL_H_
