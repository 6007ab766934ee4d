// The initial guess of Optimize (initial_guess.h): the default (kAuto) chooses the chordal
// relaxation from a poor odometry start and keeps a warm start, the names of the choices, and
// the spanning tree (core's InitializeFromSpanningTree) on a simulated chain of the built-ins.
#include "cairn/solvers/initial_guess.h"

#include <vector>

#include "cairn/core/robust_kernel.h"
#include "cairn/core/spanning_tree.h"
#include "cairn/solvers/optimizer.h"
#include "cairn/toolkit/simulation.h"
#include "gtest/gtest.h"
#include "simulation_test_util.h"

namespace cairn {
namespace {

// The default initial guess: chordal from a poor odometry start (the same optimum), the
// estimates when they are already better (a warm start), the estimates under robust kernels.
TEST(InitialGuessTest, AutoStartsChordalFromOdometryAndKeepsAWarmStart) {
  for (World world : {World::kManhattan, World::kSphere}) {
    SCOPED_TRACE(WorldName(world));
    SimulationOptions simulation;
    simulation.pose_count = IsPlanarWorld(world) ? 150 : 72;
    simulation.poses_per_ring = 12;
    simulation.rotation_sigma = 0.05;
    simulation.seed = 3;
    const PoseGraph simulated = testing::Simulated(testing::InWorld(world, simulation));
    PoseGraph from_odometry = simulated;
    OptimizerSummary reference;
    ASSERT_TRUE(Optimize(&from_odometry, OptimizerOptions::FromEstimates(), &reference).ok());

    PoseGraph graph = simulated;
    OptimizerSummary summary;
    ASSERT_TRUE(Optimize(&graph, OptimizerOptions(), &summary).ok());
    EXPECT_EQ(summary.initial_guess.used, InitialGuess::kChordal);
    EXPECT_LT(summary.initial_guess.guess_chi2, summary.initial_guess.estimates_chi2);
    EXPECT_NEAR(summary.initial_chi2, summary.initial_guess.guess_chi2,
                1e-12 * summary.initial_chi2);  // summation order
    EXPECT_TRUE(summary.converged) << summary.termination;
    EXPECT_NEAR(summary.final_chi2, reference.final_chi2, 1e-6 * reference.final_chi2);
    EXPECT_LE(summary.iterations, reference.iterations);

    OptimizerSummary warm;
    ASSERT_TRUE(Optimize(&graph, OptimizerOptions(), &warm).ok());
    EXPECT_EQ(warm.initial_guess.used, InitialGuess::kEstimates);
    EXPECT_NEAR(warm.final_chi2, summary.final_chi2, 1e-9 * summary.final_chi2);

    PoseGraph robust = simulated;
    RobustKernel cauchy;
    cauchy.type = RobustKernel::Type::kCauchy;
    ASSERT_TRUE(robust.SetRobustKernel(robust.factors().size() - 1, cauchy).ok());
    InitialGuessReport report;
    ASSERT_TRUE(ApplyInitialGuess(InitialGuess::kAuto, true, &robust, &report).ok());
    EXPECT_EQ(report.used, InitialGuess::kEstimates);
    EXPECT_EQ(robust.vertices()[5].estimate, simulated.vertices()[5].estimate);
  }
}

TEST(InitialGuessTest, NamesRoundTrip) {
  testing::ExpectNamesRoundTrip(&ParseInitialGuess, &InitialGuessName,
                                {InitialGuess::kEstimates, InitialGuess::kSpanningTree,
                                 InitialGuess::kChordal, InitialGuess::kAuto},
                                "odometry");
}

TEST(SpanningTreeTest, ChainOfOdometryHasZeroChi2AndKeepsTheRoot) {
  SimulationOptions options;
  options.pose_count = 30;
  options.poses_per_ring = 30;  // one ring: odometry only, a chain
  SimulatedGraph truth;
  PoseGraph graph = testing::Simulated(options, &truth);
  ASSERT_EQ(graph.factors().size(), 29u);
  // Scramble every estimate but the root's.
  for (const Vertex& vertex : std::vector<Vertex>(graph.vertices())) {
    if (vertex.id == 0) continue;
    const double scrambled[7] = {1.0 * vertex.id, -2.0, 0.5, 0.1, 0.2, 0.3, 0.9};
    ASSERT_TRUE(graph.SetEstimate(vertex.id, scrambled).ok());
  }
  const Vertex root_before = graph.vertices()[0];
  ASSERT_TRUE(InitializeFromSpanningTree(&graph).ok());
  for (int k = 0; k < 7; ++k) EXPECT_EQ(graph.vertices()[0].estimate[k], root_before.estimate[k]);
  double chi2 = -1;
  ASSERT_TRUE(ComputeChi2(graph, &chi2).ok());
  EXPECT_LT(chi2, 1e-16);
}

}  // namespace
}  // namespace cairn
