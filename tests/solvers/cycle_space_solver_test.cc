// OptimizeCycleSpace on small simulated graphs: the same chi2 as the vertex-space Optimize to
// 1e-6 relative and the same poses (both keep the gauge vertex where it is), every loop closed to
// 1e-9, for both methods, SE2 and SE3; path equations honored; FIX'd vertices held; bad input
// returns a Status without touching the graph.
#include "cairn/solvers/cycle_space_solver.h"

#include <cmath>
#include <vector>

#include "cairn/core/graph_io.h"
#include "cairn/core/pose.h"
#include "cairn/solvers/chordal_initialization.h"
#include "cairn/solvers/optimizer.h"
#include "gtest/gtest.h"
#include "simulation_test_util.h"

namespace cairn {
namespace {

PoseGraph Simulated(World world, int64_t poses, int64_t random_loops,
                    double loop_probability = 1.0) {
  SimulationOptions options;
  options.world = world;
  options.pose_count = poses;
  options.random_loop_closures = random_loops;
  options.loop_probability = loop_probability;
  return testing::Simulated(options);
}

// Vertex-space reference: chordal start, Gauss-Newton-like LM to tight tolerances.
PoseGraph VertexSpaceOptimum(const PoseGraph& input, OptimizerSummary* summary) {
  PoseGraph graph = input;
  EXPECT_TRUE(InitializeChordal(&graph).ok());
  OptimizerOptions options;
  options.function_tolerance = 1e-14;
  options.gradient_tolerance = 1e-14;
  options.parameter_tolerance = 1e-14;
  const Status status = Optimize(&graph, options, summary);
  EXPECT_TRUE(status.ok()) << status.ToString();
  return graph;
}

double MaxPoseDifference(const PoseGraph& a, const PoseGraph& b) {
  double worst = 0.0;
  for (size_t i = 0; i < a.vertices().size(); ++i) {
    const double* x = a.vertices()[i].estimate.data();
    const double* y = b.vertices()[i].estimate.data();
    if (IsPoseOfKind(a.vertices()[i], VertexKind::kSE2)) {
      worst = std::max(
          {worst, std::abs(x[0] - y[0]), std::abs(x[1] - y[1]), std::abs(WrapAngle(x[2] - y[2]))});
    } else {
      const SE3 d = SE3::FromArray(x).Between(SE3::FromArray(y));
      worst = std::max({worst, d.t.cwiseAbs().maxCoeff(), Eigen::AngleAxisd(d.q).angle()});
    }
  }
  return worst;
}

void ExpectSameOptimum(const PoseGraph& input, CycleSolverOptions::Method method,
                       CycleBasisKind basis = CycleBasisKind::kShortCycles) {
  OptimizerSummary vertex_summary;
  const PoseGraph reference = VertexSpaceOptimum(input, &vertex_summary);
  PoseGraph graph = input;
  CycleSolverOptions options;
  options.method = method;
  options.basis = basis;
  CycleSolverSummary summary;
  const Status status = OptimizeCycleSpace(&graph, options, &summary);
  ASSERT_TRUE(status.ok()) << status.ToString();
  EXPECT_TRUE(summary.converged) << summary.termination;
  EXPECT_GT(summary.loops, 0);
  EXPECT_EQ(summary.loops, summary.edges - summary.vertices + summary.components);
  EXPECT_LE(summary.max_loop_residual, 1e-9);
  EXPECT_NEAR(summary.final_chi2, vertex_summary.final_chi2, 1e-6 * vertex_summary.final_chi2);
  EXPECT_NEAR(summary.edge_chi2, summary.final_chi2, 1e-6 * summary.final_chi2);
  double chi2 = 0.0;
  ASSERT_TRUE(ComputeChi2(graph, &chi2).ok());
  EXPECT_DOUBLE_EQ(chi2, summary.final_chi2);
  EXPECT_LT(MaxPoseDifference(graph, reference), 1e-5);
}

TEST(CycleSpaceSolverTest, LagrangeMatchesVertexSpaceSE2) {
  for (CycleBasisKind basis : {CycleBasisKind::kShortCycles, CycleBasisKind::kFundamental}) {
    SCOPED_TRACE(CycleBasisKindName(basis));
    ExpectSameOptimum(Simulated(World::kCorridor, 300, 4), CycleSolverOptions::Method::kLagrange,
                      basis);
    ExpectSameOptimum(Simulated(World::kManhattan, 200, 0, 0.3),
                      CycleSolverOptions::Method::kLagrange, basis);
  }
}

TEST(CycleSpaceSolverTest, LagrangeMatchesVertexSpaceSE3) {
  for (CycleBasisKind basis : {CycleBasisKind::kShortCycles, CycleBasisKind::kFundamental}) {
    SCOPED_TRACE(CycleBasisKindName(basis));
    ExpectSameOptimum(Simulated(World::kSphere, 100, 0, 0.5), CycleSolverOptions::Method::kLagrange,
                      basis);
    ExpectSameOptimum(Simulated(World::kGrid3d, 150, 3), CycleSolverOptions::Method::kLagrange,
                      basis);
  }
}

TEST(CycleSpaceSolverTest, AugmentedLagrangianMatchesVertexSpace) {
  ExpectSameOptimum(Simulated(World::kCorridor, 150, 3),
                    CycleSolverOptions::Method::kAugmentedLagrangian);
  ExpectSameOptimum(Simulated(World::kSphere, 64, 0, 0.3),
                    CycleSolverOptions::Method::kAugmentedLagrangian);
}

TEST(CycleSpaceSolverTest, StartFromEstimatesReachesTheSameOptimum) {
  const PoseGraph input = Simulated(World::kCorridor, 200, 3);
  PoseGraph from_measurements = input, from_estimates = input;
  CycleSolverOptions options;
  CycleSolverSummary a, b;
  ASSERT_TRUE(OptimizeCycleSpace(&from_measurements, options, &a).ok());
  options.start = CycleSolverOptions::Start::kEstimates;
  ASSERT_TRUE(OptimizeCycleSpace(&from_estimates, options, &b).ok());
  EXPECT_TRUE(b.converged);
  EXPECT_NEAR(a.final_chi2, b.final_chi2, 1e-9 * a.final_chi2);
  EXPECT_LT(MaxPoseDifference(from_measurements, from_estimates), 1e-6);
}

TEST(CycleSpaceSolverTest, PathEquationAnchorsTheEndOfALoopFreeCorridor) {
  // No loops: the optimum is the odometry; a path equation 0 -> last (a surveyed relative pose
  // 1 m off the odometry's) must hold exactly afterwards, and chi2 rises.
  PoseGraph graph = Simulated(World::kCorridor, 120, 0);
  const VertexId last = graph.vertices().back().id;
  const SE2 odometry_end = SE2::FromArray(graph.vertices().front().estimate.data())
                               .Between(SE2::FromArray(graph.vertices().back().estimate.data()));
  const SE2 surveyed(odometry_end.t.x() + 1.0, odometry_end.t.y() - 0.5, odometry_end.theta + 0.02);
  CycleSolverOptions options;
  PathEquation path;
  path.from = 0;
  path.to = last;
  surveyed.ToArray(path.reference.data());
  options.path_equations = {path};
  CycleSolverSummary summary;
  ASSERT_TRUE(OptimizeCycleSpace(&graph, options, &summary).ok());
  EXPECT_EQ(summary.loops, 0);
  EXPECT_EQ(summary.path_equations, 1);
  EXPECT_TRUE(summary.converged);
  EXPECT_LE(summary.max_loop_residual, 1e-9);
  const SE2 end = SE2::FromArray(graph.vertices().front().estimate.data())
                      .Between(SE2::FromArray(graph.FindVertex(last)->estimate.data()));
  EXPECT_NEAR(end.t.x(), surveyed.t.x(), 1e-8);
  EXPECT_NEAR(end.t.y(), surveyed.t.y(), 1e-8);
  EXPECT_NEAR(WrapAngle(end.theta - surveyed.theta), 0.0, 1e-8);
  // Odometry alone has chi2 0 (no loops): the surveyed end, 1.1 m off, costs something.
  EXPECT_GT(summary.final_chi2, 0.1);
  // The same constraint as a FIX'd end vertex placed at the surveyed pose in vertex space.
  PoseGraph fixed = Simulated(World::kCorridor, 120, 0);
  const SE2 anchored = SE2::FromArray(fixed.vertices().front().estimate.data()) * surveyed;
  double xyt[3];
  anchored.ToArray(xyt);
  ASSERT_TRUE(fixed.SetEstimate(last, xyt).ok());
  ASSERT_TRUE(fixed.SetFixed(0, true).ok());
  ASSERT_TRUE(fixed.SetFixed(last, true).ok());
  OptimizerSummary vertex_summary;
  OptimizerOptions vertex_options;
  vertex_options.function_tolerance = 1e-14;
  ASSERT_TRUE(Optimize(&fixed, vertex_options, &vertex_summary).ok());
  EXPECT_NEAR(summary.final_chi2, vertex_summary.final_chi2, 1e-6 * vertex_summary.final_chi2);
  // And cycle space treats the second FIX'd vertex as that path equation itself.
  PoseGraph fixed_cycle = Simulated(World::kCorridor, 120, 0);
  ASSERT_TRUE(fixed_cycle.SetEstimate(last, xyt).ok());
  ASSERT_TRUE(fixed_cycle.SetFixed(0, true).ok());
  ASSERT_TRUE(fixed_cycle.SetFixed(last, true).ok());
  CycleSolverSummary fixed_summary;
  ASSERT_TRUE(OptimizeCycleSpace(&fixed_cycle, CycleSolverOptions(), &fixed_summary).ok());
  EXPECT_EQ(fixed_summary.path_equations, 1);
  EXPECT_NEAR(fixed_summary.final_chi2, vertex_summary.final_chi2,
              1e-6 * vertex_summary.final_chi2);
  EXPECT_LT(MaxPoseDifference(fixed_cycle, fixed), 1e-6);
}

// smallGrid3D (125 poses, 297 edges, 173 loops) from its measurements: the full Gauss-Newton step
// overshoots (without the line search it does not converge: chi2 grows to ~1e18 in 100
// iterations); the l1-merit line search reaches the vertex-space optimum with every loop closed in
// ~24. Both get 30 iterations (the test's time).
TEST(CycleSpaceSolverTest, LineSearchConvergesWhereTheFullStepOvershoots) {
  PoseGraph input(&testing::BuiltinRegistry());
  CAIRN_READ_DATASET_OR_SKIP("smallGrid3D.g2o", &input);
  CycleSolverOptions options;
  options.max_iterations = 30;
  options.line_search = false;
  // The fundamental basis' long loops are strongly nonlinear: there the full step diverges
  // (the short basis' full step converges on this graph).
  options.basis = CycleBasisKind::kFundamental;
  PoseGraph full_step = input;
  CycleSolverSummary summary;
  ASSERT_TRUE(OptimizeCycleSpace(&full_step, options, &summary).ok());
  EXPECT_FALSE(summary.converged)
      << "the full step converged: the test no longer exercises the line search";
  OptimizerSummary vertex_summary;
  const PoseGraph reference = VertexSpaceOptimum(input, &vertex_summary);
  options.line_search = true;
  PoseGraph graph = input;
  ASSERT_TRUE(OptimizeCycleSpace(&graph, options, &summary).ok());
  EXPECT_TRUE(summary.converged) << summary.termination << " after " << summary.iterations;
  EXPECT_GT(summary.line_search_steps + summary.second_order_corrections, 0);
  EXPECT_LE(summary.max_loop_residual, 1e-9);
  EXPECT_NEAR(summary.final_chi2, vertex_summary.final_chi2, 1e-6 * vertex_summary.final_chi2);
  EXPECT_LT(MaxPoseDifference(graph, reference), 1e-5);
}

// A loop tolerance below double precision's reach: the solver stops once chi2 and the loop
// errors stop moving, says STALLED (not converged), and the graph is at the optimum anyway.
TEST(CycleSpaceSolverTest, StopsAtTheRoundOffFloor) {
  const PoseGraph input = Simulated(World::kCorridor, 300, 4);
  OptimizerSummary vertex_summary;
  VertexSpaceOptimum(input, &vertex_summary);
  PoseGraph graph = input;
  CycleSolverOptions options;
  options.constraint_tolerance = 1e-30;
  CycleSolverSummary summary;
  ASSERT_TRUE(OptimizeCycleSpace(&graph, options, &summary).ok());
  EXPECT_EQ(summary.termination, "STALLED");
  EXPECT_FALSE(summary.converged);
  EXPECT_LT(summary.iterations, 25);
  EXPECT_LE(summary.max_loop_residual, 1e-9);
  EXPECT_NEAR(summary.final_chi2, vertex_summary.final_chi2, 1e-6 * vertex_summary.final_chi2);
}

// Too many overlapping loops for the reduced system: refused before the solve, naming the limit,
// with the graph untouched.
TEST(CycleSpaceSolverTest, RefusesAReducedSystemAboveTheLimit) {
  PoseGraph graph = Simulated(World::kManhattan, 200, 0, 0.3);
  const PoseGraph before = graph;
  CycleSolverOptions options;
  options.max_reduced_nonzeros = 50;
  CycleSolverSummary summary;
  Status status = OptimizeCycleSpace(&graph, options, &summary);
  testing::ExpectError(status, Status::Code::kFailedPrecondition, "max_reduced_nonzeros");
  options = CycleSolverOptions();
  options.max_reduced_products = 10;
  status = OptimizeCycleSpace(&graph, options, &summary);
  testing::ExpectError(status, Status::Code::kFailedPrecondition, "max_reduced_products");
  for (size_t i = 0; i < before.vertices().size(); ++i) {
    EXPECT_EQ(graph.vertices()[i].estimate, before.vertices()[i].estimate);
  }
}

TEST(CycleSpaceSolverTest, BadInputIsAStatusAndLeavesTheGraph) {
  PoseGraph graph = Simulated(World::kCorridor, 50, 2);
  const PoseGraph before = graph;
  CycleSolverSummary summary;
  CycleSolverOptions options;
  options.max_iterations = 0;
  EXPECT_EQ(OptimizeCycleSpace(&graph, options, &summary).code(), Status::Code::kInvalidArgument);
  options = CycleSolverOptions();
  options.constraint_tolerance = -1.0;
  EXPECT_FALSE(OptimizeCycleSpace(&graph, options, &summary).ok());
  options = CycleSolverOptions();
  PathEquation path;
  path.from = 0;
  path.to = 999;
  options.path_equations = {path};
  Status status = OptimizeCycleSpace(&graph, options, &summary);
  EXPECT_NE(status.message().find("no such vertex"), std::string::npos) << status.message();
  path.to = 0;
  options.path_equations = {path};
  EXPECT_FALSE(OptimizeCycleSpace(&graph, options, &summary).ok());
  // A cycle of path equations (0 -> 10 -> 20 -> 0) is implied or contradictory: refused.
  std::vector<PathEquation> cycle(3);
  const VertexId ends[3][2] = {{0, 10}, {10, 20}, {20, 0}};
  for (int i = 0; i < 3; ++i) {
    cycle[i].from = ends[i][0];
    cycle[i].to = ends[i][1];
    SE2::FromArray(graph.FindVertex(ends[i][0])->estimate.data())
        .Between(SE2::FromArray(graph.FindVertex(ends[i][1])->estimate.data()))
        .ToArray(cycle[i].reference.data());
  }
  options.path_equations = {cycle[0], cycle[1]};
  EXPECT_TRUE(OptimizeCycleSpace(&graph, options, &summary).ok());
  graph = before;
  options.path_equations = cycle;
  status = OptimizeCycleSpace(&graph, options, &summary);
  testing::ExpectError(status, Status::Code::kInvalidArgument, "already joined");
  EXPECT_EQ(MaxPoseDifference(graph, before), 0.0);

  PoseGraph empty(&testing::BuiltinRegistry());
  EXPECT_FALSE(OptimizeCycleSpace(&empty, CycleSolverOptions(), &summary).ok());

  // An absolute prior: not a relative pose; the message points to the vertex-space solver.
  PoseGraph with_prior = testing::GraphFromText(
      "VERTEX_SE2 0 0 0 0\nVERTEX_SE2 1 1 0 0\nEDGE_SE2 0 1 1 0 0 1 0 0 1 0 1\n"
      "EDGE_PRIOR_SE2 1 1 0 0 1 0 0 1 0 1\n");
  status = OptimizeCycleSpace(&with_prior, CycleSolverOptions(), &summary);
  testing::ExpectError(status, Status::Code::kFailedPrecondition, "vertex-space");

  // A robust kernel.
  PoseGraph robust = Simulated(World::kCorridor, 50, 2);
  RobustKernel kernel;
  kernel.type = RobustKernel::Type::kHuber;
  ASSERT_TRUE(SetLoopClosureRobustKernels(kernel, &robust, nullptr).ok());
  status = OptimizeCycleSpace(&robust, CycleSolverOptions(), &summary);
  EXPECT_NE(status.message().find("robust kernel"), std::string::npos) << status.message();
}

TEST(CycleSpaceSolverTest, ParsesMethodNames) {
  CycleSolverOptions::Method method;
  ASSERT_TRUE(ParseCycleMethod("augmented_lagrangian", &method).ok());
  EXPECT_EQ(method, CycleSolverOptions::Method::kAugmentedLagrangian);
  EXPECT_STREQ(CycleMethodName(method), "augmented_lagrangian");
  EXPECT_FALSE(ParseCycleMethod("newton", &method).ok());
}

}  // namespace
}  // namespace cairn
