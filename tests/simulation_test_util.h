// Helpers of the tests that run on simulated worlds (cairn::toolkit's Simulate) over the
// built-in factors. Includes builtin_test_util.h and test_util.h.
#ifndef CAIRN_TESTS_SIMULATION_TEST_UTIL_H_
#define CAIRN_TESTS_SIMULATION_TEST_UTIL_H_

#include <algorithm>
#include <cmath>
#include <vector>

#include "builtin_test_util.h"
#include "cairn/core/pose_graph.h"
#include "cairn/core/status.h"
#include "cairn/core/vertex.h"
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

// A simulated graph with planted wrong loop closures (SimulationOptions::outlier_ratio) and the
// same graph without them.
struct Planted {
  PoseGraph graph;    // with the outliers (the last factors)
  PoseGraph without;  // the same graph without them
  std::vector<size_t> outliers;
};

inline Planted PlantedGraph(World world, int poses, double outlier_ratio, unsigned seed) {
  SimulationOptions simulation = InWorld(world, SimulationOptions());
  simulation.pose_count = poses;
  simulation.seed = seed;
  simulation.outlier_ratio = outlier_ratio;
  SimulatedGraph truth;
  Planted planted{Simulated(simulation, &truth), PoseGraph(&BuiltinRegistry()),
                  truth.outlier_factors};
  for (const Vertex& vertex : planted.graph.vertices())
    EXPECT_TRUE(planted.without.AddVertex(vertex).ok());
  for (size_t f = 0; f < planted.graph.factors().size(); ++f) {
    if (std::find(planted.outliers.begin(), planted.outliers.end(), f) == planted.outliers.end()) {
      EXPECT_TRUE(planted.without.AddFactor(planted.graph.factors()[f]).ok());
    }
  }
  return planted;
}

// RMS distance between the positions of two estimates of one graph's vertices (both hold
// vertex 0 where the file has it, so no alignment is needed).
inline double PositionRms(const PoseGraph& a, const PoseGraph& b) {
  double sum = 0.0;
  for (size_t v = 0; v < a.vertices().size(); ++v) {
    const bool planar = IsPoseOfKind(a.vertices()[v], VertexKind::kSE2);
    for (int k = 0; k < (planar ? 2 : 3); ++k) {
      const double d = a.vertices()[v].estimate[k] - b.vertices()[v].estimate[k];
      sum += d * d;
    }
  }
  return std::sqrt(sum / a.vertices().size());
}

}  // namespace cairn::testing

#endif  // CAIRN_TESTS_SIMULATION_TEST_UTIL_H_
