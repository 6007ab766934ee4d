// Helpers of the tests that run on simulated worlds (cairn::toolkit's Simulate) over the
// built-in factors. Includes builtin_test_util.h and test_util.h.
#ifndef CAIRN_TESTS_SIMULATION_TEST_UTIL_H_
#define CAIRN_TESTS_SIMULATION_TEST_UTIL_H_

#include "builtin_test_util.h"
#include "cairn/core/pose_graph.h"
#include "cairn/core/status.h"
#include "cairn/toolkit/simulation.h"
#include "gtest/gtest.h"

namespace cairn::testing {

// `options` simulating `world`.
inline SimulationOptions InWorld(World world, SimulationOptions options) {
  options.world = world;
  return options;
}

// The graph Simulate makes from `options` over the built-in factors, its truth into `truth` if
// not null; a failure fails the test.
inline PoseGraph Simulated(const SimulationOptions& options, SimulatedGraph* truth = nullptr) {
  PoseGraph graph(&BuiltinRegistry());
  const Status status = Simulate(options, &graph, truth);
  EXPECT_TRUE(status.ok()) << status.ToString();
  return graph;
}

}  // namespace cairn::testing

#endif  // CAIRN_TESTS_SIMULATION_TEST_UTIL_H_
