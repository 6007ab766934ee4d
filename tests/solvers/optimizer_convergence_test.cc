// Optimize on simulated graphs with ground truth: convergence from the odometry (chi2 near its
// degrees of freedom, positions closer to the truth), every algorithm and sparse library to the
// same optimum, single-thread determinism, and the nested-dissection order reaching Ceres' own
// optimum.
#include <algorithm>
#include <cmath>
#include <string>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "cairn/factors/graph_builders.h"
#include "cairn/solvers/optimizer.h"
#include "cairn/toolkit/simulation.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "simulation_test_util.h"

namespace cairn {
namespace {

using testing::BuiltinRegistry;
using ::testing::ElementsAre;

// Mean position error after aligning the first pose with its ground truth; `isometry` reads a
// pose of the graph's kind as an Eigen isometry (testing::Isometry2 or testing::Isometry3).
template <typename Isometry>
double MeanPositionError(const PoseGraph& graph, const SimulatedGraph& truth,
                         Isometry (*isometry)(const double*)) {
  const Isometry align = isometry(truth.ground_truth[0].data()) *
                         isometry(graph.FindVertex(truth.ids[0])->estimate.data()).inverse();
  double sum = 0.0;
  for (size_t i = 0; i < truth.ids.size(); ++i) {
    const Isometry estimate = align * isometry(graph.FindVertex(truth.ids[i])->estimate.data());
    sum += (estimate.translation() - isometry(truth.ground_truth[i].data()).translation()).norm();
  }
  return sum / truth.ids.size();
}

// chi2 at the optimum ~ chi2(dof), dof = residual dimensions - free parameters.
void ExpectChi2NearDegreesOfFreedom(double chi2, int error_size, int tangent_size,
                                    const PoseGraph& graph) {
  const int dof = error_size * static_cast<int>(graph.factors().size()) -
                  tangent_size * (static_cast<int>(graph.vertices().size()) - 1);
  ASSERT_GT(dof, 20);
  const double band = std::max(0.25, 4.0 * std::sqrt(2.0 / dof));
  EXPECT_GT(chi2 / dof, 1.0 - band) << "chi2 " << chi2 << " dof " << dof;
  EXPECT_LT(chi2 / dof, 1.0 + band) << "chi2 " << chi2 << " dof " << dof;
}

// Optimizes `graph` from its estimates (the odometry: the solver's own convergence) and expects
// it to converge to chi2 near its degrees of freedom (`dimension`, the error and tangent size of
// its poses) with the mean position error against `truth` at least halved; returns the summary
// and sets `final_error` for the caller's own checks.
template <typename Isometry>
OptimizerSummary ExpectConvergesFromOdometry(PoseGraph* graph, const SimulatedGraph& truth,
                                             int dimension, Isometry (*isometry)(const double*),
                                             double* final_error) {
  const double initial_error = MeanPositionError(*graph, truth, isometry);
  OptimizerSummary summary;
  const Status status = Optimize(graph, OptimizerOptions::FromEstimates(), &summary);
  EXPECT_TRUE(status.ok()) << status.ToString();
  EXPECT_EQ(summary.termination, "CONVERGENCE");
  EXPECT_LT(summary.final_chi2, 0.1 * summary.initial_chi2);
  ExpectChi2NearDegreesOfFreedom(summary.final_chi2, dimension, dimension, *graph);
  *final_error = MeanPositionError(*graph, truth, isometry);
  EXPECT_LT(*final_error, 0.5 * initial_error) << "initial " << initial_error;
  return summary;
}

TEST(OptimizerConvergenceTest, SimulatedSphere) {
  SimulationOptions simulation;
  simulation.pose_count = 72;
  simulation.poses_per_ring = 12;
  simulation.seed = 3;
  SimulatedGraph truth;
  PoseGraph graph = testing::Simulated(simulation, &truth);
  ASSERT_EQ(graph.vertices().size(), 72u);
  double final_error = 0.0;
  const OptimizerSummary summary =
      ExpectConvergesFromOdometry(&graph, truth, 6, testing::Isometry3, &final_error);
  EXPECT_TRUE(summary.converged);
  EXPECT_GT(summary.iterations, 0);
  EXPECT_THAT(summary.constant_vertices, ElementsAre(0));
  EXPECT_LT(final_error, 0.2);  // metres, sphere of radius 10 with 5 cm noise
}

TEST(OptimizerConvergenceTest, SimulatedManhattan) {
  SimulationOptions simulation;
  simulation.pose_count = 150;
  simulation.poses_per_ring = 30;
  simulation.scale = 2.0;
  simulation.seed = 5;
  SimulatedGraph truth;
  PoseGraph graph = testing::Simulated(testing::InWorld(World::kManhattan, simulation), &truth);
  ASSERT_EQ(graph.vertices().size(), 150u);
  ASSERT_GT(graph.factors().size(), graph.vertices().size() + 20);  // loop closures
  double final_error = 0.0;
  ExpectConvergesFromOdometry(&graph, truth, 3, testing::Isometry2, &final_error);
}

TEST(OptimizerConvergenceTest, EveryAlgorithmAndSparseLibraryConverges) {
  SimulationOptions simulation;
  simulation.pose_count = 60;
  simulation.poses_per_ring = 20;
  simulation.scale = 2.0;
  PoseGraph original = testing::Simulated(testing::InWorld(World::kManhattan, simulation));
  double reference = -1.0;
  for (const char* algorithm : {"lm", "gn", "dogleg"}) {
    for (const char* library : {"suitesparse", "eigen"}) {
      SCOPED_TRACE(std::string(algorithm) + " / " + library);
      OptimizerOptions options;
      ASSERT_TRUE(ParseAlgorithm(algorithm, &options.algorithm).ok());
      ASSERT_TRUE(ParseSparseLibrary(library, &options.sparse_library).ok());
      EXPECT_STREQ(AlgorithmName(options.algorithm), algorithm);
      options.function_tolerance = 1e-10;
      PoseGraph graph = original;
      OptimizerSummary summary;
      const Status status = Optimize(&graph, options, &summary);
      ASSERT_TRUE(status.ok()) << status.ToString();
      EXPECT_TRUE(summary.converged) << summary.termination;
      if (reference < 0) reference = summary.final_chi2;
      EXPECT_NEAR(summary.final_chi2, reference, 1e-6 * reference);
    }
  }
}

TEST(OptimizerDeterminismTest, OneThreadIsBitIdentical) {
  SimulationOptions simulation;
  simulation.pose_count = 50;
  simulation.poses_per_ring = 10;
  PoseGraph first = testing::Simulated(simulation);
  PoseGraph second = first;
  OptimizerOptions options;
  options.num_threads = 1;
  OptimizerSummary summary_first, summary_second;
  ASSERT_TRUE(Optimize(&first, options, &summary_first).ok());
  ASSERT_TRUE(Optimize(&second, options, &summary_second).ok());
  EXPECT_EQ(summary_first.final_chi2, summary_second.final_chi2);
  EXPECT_EQ(summary_first.initial_chi2, summary_second.initial_chi2);
  EXPECT_EQ(summary_first.iterations, summary_second.iterations);
  ASSERT_EQ(first.vertices().size(), second.vertices().size());
  for (size_t i = 0; i < first.vertices().size(); ++i) {
    for (int k = 0; k < 7; ++k) {
      ASSERT_EQ(first.vertices()[i].estimate[k], second.vertices()[i].estimate[k]) << i << " " << k;
    }
  }
  double chi2_first = 0, chi2_second = 0;
  ASSERT_TRUE(ComputeChi2(first, &chi2_first).ok());
  ASSERT_TRUE(ComputeChi2(second, &chi2_second).ok());
  EXPECT_EQ(chi2_first, chi2_second);
  // A freshly simulated graph with the same seed gives the same result too.
  PoseGraph third = testing::Simulated(simulation);
  OptimizerSummary summary_third;
  ASSERT_TRUE(Optimize(&third, options, &summary_third).ok());
  EXPECT_EQ(summary_third.final_chi2, summary_first.final_chi2);
}

// The nested-dissection order handed to Ceres (one elimination group per block, the constant
// blocks in a last group): the same optimum as Ceres' own order, with a FIX'd vertex and with a
// component whose rotation alone is held (one position prior).
TEST(OptimizerOrderingTest, NestedDissectionReachesCeresOptimum) {
  for (bool fixed : {true, false}) {
    SCOPED_TRACE(fixed ? "FIX'd vertex" : "rotation held by one position prior");
    SimulationOptions simulation;
    simulation.pose_count = 200;
    simulation.seed = 9;
    PoseGraph graph = testing::Simulated(testing::InWorld(World::kManhattan, simulation));
    if (fixed) {
      ASSERT_TRUE(graph.SetFixed(graph.vertices()[40].id, true).ok());
    } else {
      const Eigen::Vector2d position(graph.vertices()[40].estimate[0],
                                     graph.vertices()[40].estimate[1]);
      ASSERT_TRUE(AddPositionPrior(&graph, graph.vertices()[40].id, position,
                                   100.0 * Eigen::Matrix2d::Identity())
                      .ok());
    }
    OptimizerOptions options = OptimizerOptions::FromEstimates();
    options.ordering = OptimizerOptions::Ordering::kCeres;
    options.minimizer = OptimizerOptions::Minimizer::kCeres;  // the order as Ceres takes it
    PoseGraph reference = graph;
    OptimizerSummary reference_summary;
    ASSERT_TRUE(Optimize(&reference, options, &reference_summary).ok());
    EXPECT_EQ(reference_summary.ordering, "ceres");

    options.ordering = OptimizerOptions::Ordering::kNestedDissection;
    OptimizerSummary summary;
    ASSERT_TRUE(Optimize(&graph, options, &summary).ok());
    EXPECT_EQ(summary.ordering, "metis");
    EXPECT_TRUE(summary.converged) << summary.termination;
    EXPECT_NEAR(summary.final_chi2, reference_summary.final_chi2,
                1e-9 * reference_summary.final_chi2);
    if (!fixed) {
      EXPECT_FALSE(summary.rotation_constant_vertices.empty());
    }

    options.sparse_library = OptimizerOptions::SparseLibrary::kEigen;  // takes no order
    PoseGraph eigen = reference;
    ASSERT_TRUE(Optimize(&eigen, options, &summary).ok());
    EXPECT_EQ(summary.ordering, "ceres");
  }
}

}  // namespace
}  // namespace cairn
