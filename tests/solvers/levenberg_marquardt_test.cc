// cairn's own sparse Levenberg-Marquardt (solvers/src/levenberg_marquardt.h) against Ceres' on
// the same problems, where it hands over to Ceres, and how it fails.
#include <cmath>
#include <limits>
#include <memory>
#include <string>

#include <ceres/autodiff_cost_function.h>

#include "builtin_test_util.h"
#include "cairn/core/graph_io.h"
#include "cairn/factors/builtin_factors.h"
#include "cairn/factors/graph_builders.h"
#include "cairn/solvers/optimizer.h"
#include "cairn/toolkit/simulation.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "simulation_test_util.h"
#include "test_util.h"

namespace cairn {
namespace {

using ::testing::HasSubstr;

// Tight tests, so that both minimizers end at the optimum itself: no relative-decrease stop (so
// no chord step either), the gradient and step tests end them.
OptimizerOptions Tight(OptimizerOptions::Minimizer minimizer) {
  OptimizerOptions options = OptimizerOptions::FromEstimates();
  options.minimizer = minimizer;
  options.function_tolerance = 0.0;
  options.gradient_tolerance = 1e-14;
  options.parameter_tolerance = 1e-14;
  return options;
}

// Optimizes copies of `graph` with both minimizers and expects one optimum: chi2 to 1e-9
// relative, every estimate to 1e-6.
void ExpectSameOptimumAsCeres(const PoseGraph& graph, OptimizerOptions::Algorithm algorithm) {
  PoseGraph ours = graph, theirs = graph;
  OptimizerOptions options = Tight(OptimizerOptions::Minimizer::kAuto);
  options.algorithm = algorithm;
  OptimizerSummary our_summary, their_summary;
  ASSERT_TRUE(Optimize(&ours, options, &our_summary).ok());
  options.minimizer = OptimizerOptions::Minimizer::kCeres;
  ASSERT_TRUE(Optimize(&theirs, options, &their_summary).ok());
  EXPECT_EQ(our_summary.minimizer, "cairn");
  EXPECT_EQ(their_summary.minimizer, "ceres");
  EXPECT_TRUE(our_summary.converged) << our_summary.termination;
  EXPECT_LT(our_summary.final_chi2, our_summary.initial_chi2);
  EXPECT_NEAR(our_summary.initial_chi2, their_summary.initial_chi2,
              1e-12 * their_summary.initial_chi2);
  EXPECT_NEAR(our_summary.final_chi2, their_summary.final_chi2, 1e-9 * their_summary.final_chi2);
  double our_chi2 = 0.0;
  ASSERT_TRUE(ComputeChi2(ours, &our_chi2).ok());
  EXPECT_NEAR(our_chi2, our_summary.final_chi2, 1e-12 * our_chi2);  // the summary is the graph's
  for (size_t v = 0; v < ours.vertices().size(); ++v) {
    for (int k = 0; k < ours.VariableTypeOf(ours.vertices()[v]).ambient_size; ++k) {
      EXPECT_NEAR(ours.vertices()[v].estimate[k], theirs.vertices()[v].estimate[k], 1e-6)
          << "vertex " << ours.vertices()[v].id << " coordinate " << k;
    }
  }
  // One linear solve per iteration; the trace starts at the initial chi2, never rises (rejected
  // steps keep the point) and ends at the final one.
  EXPECT_EQ(our_summary.linear_solves, our_summary.iterations);
  ASSERT_EQ(our_summary.trace.size(), static_cast<size_t>(our_summary.iterations) + 1);
  EXPECT_DOUBLE_EQ(our_summary.trace.front().chi2, our_summary.initial_chi2);
  EXPECT_DOUBLE_EQ(our_summary.trace.back().chi2, our_summary.final_chi2);
  for (size_t i = 1; i < our_summary.trace.size(); ++i) {
    EXPECT_LE(our_summary.trace[i].chi2, our_summary.trace[i - 1].chi2) << "iteration " << i;
  }
}

PoseGraph SimulatedWorld(World world, int poses, unsigned seed) {
  SimulationOptions simulation;
  simulation.pose_count = poses;
  simulation.seed = seed;
  return testing::Simulated(testing::InWorld(world, simulation));
}

TEST(LevenbergMarquardtTest, ReachesCeresOptimumOnPlanarAndSpatialWorlds) {
  for (World world : {World::kManhattan, World::kSphere, World::kGrid3d}) {
    SCOPED_TRACE(WorldName(world));
    const PoseGraph graph = SimulatedWorld(world, 150, 4);
    ExpectSameOptimumAsCeres(graph, OptimizerOptions::Algorithm::kLevenbergMarquardt);
    ExpectSameOptimumAsCeres(graph, OptimizerOptions::Algorithm::kGaussNewton);
  }
}

// The gauge variants: a FIX'd vertex (a constant block inside the graph), a position prior that
// holds only the rotation of its vertex (a subset manifold), and landmarks (Euclidean blocks).
TEST(LevenbergMarquardtTest, ReachesCeresOptimumWithEveryKindOfBlock) {
  {
    SCOPED_TRACE("FIX'd vertex");
    PoseGraph graph = SimulatedWorld(World::kManhattan, 120, 7);
    ASSERT_TRUE(graph.SetFixed(graph.vertices()[30].id, true).ok());
    ExpectSameOptimumAsCeres(graph, OptimizerOptions::Algorithm::kLevenbergMarquardt);
  }
  {
    SCOPED_TRACE("rotation held by one position prior");
    PoseGraph graph = SimulatedWorld(World::kManhattan, 120, 8);
    const Vertex& anchor = graph.vertices()[30];
    ASSERT_TRUE(AddPositionPrior(&graph, anchor.id,
                                 Eigen::Vector2d(anchor.estimate[0], anchor.estimate[1]),
                                 100.0 * Eigen::Matrix2d::Identity())
                    .ok());
    ExpectSameOptimumAsCeres(graph, OptimizerOptions::Algorithm::kLevenbergMarquardt);
  }
  for (const char* file : {"landmarks_se2.g2o", "landmarks_se3.g2o"}) {
    SCOPED_TRACE(file);
    PoseGraph graph(&testing::BuiltinRegistry());
    const Status read =
        ReadGraph(testing::TestGraphPath(file), GraphFormat::kAuto, ReadOptions(), &graph, nullptr);
    ASSERT_TRUE(read.ok()) << read.ToString();
    ExpectSameOptimumAsCeres(graph, OptimizerOptions::Algorithm::kLevenbergMarquardt);
  }
}

// What cairn's minimizer does not take goes to Ceres, which says so in the summary.
TEST(LevenbergMarquardtTest, HandsOverToCeresWhereItDoesNotApply) {
  const PoseGraph graph = SimulatedWorld(World::kManhattan, 60, 3);
  struct Case {
    const char* name;
    void (*change)(OptimizerOptions*, PoseGraph*);
    const char* minimizer;
  };
  const Case cases[] = {
      {"defaults", [](OptimizerOptions*, PoseGraph*) {}, "cairn"},
      {"nested dissection",
       [](OptimizerOptions* o, PoseGraph*) {
         o->ordering = OptimizerOptions::Ordering::kNestedDissection;
       },
       "cairn"},
      {"asked for Ceres",
       [](OptimizerOptions* o, PoseGraph*) { o->minimizer = OptimizerOptions::Minimizer::kCeres; },
       "ceres"},
      {"Ceres' order",
       [](OptimizerOptions* o, PoseGraph*) { o->ordering = OptimizerOptions::Ordering::kCeres; },
       "ceres"},
      {"dogleg",
       [](OptimizerOptions* o, PoseGraph*) { o->algorithm = OptimizerOptions::Algorithm::kDogleg; },
       "ceres"},
      {"Eigen",
       [](OptimizerOptions* o, PoseGraph*) {
         o->sparse_library = OptimizerOptions::SparseLibrary::kEigen;
       },
       "ceres"},
      {"robust kernel",
       [](OptimizerOptions*, PoseGraph* g) {
         RobustKernel kernel;
         kernel.type = RobustKernel::Type::kCauchy;
         ASSERT_TRUE(g->SetRobustKernel(g->factors().size() - 1, kernel).ok());
       },
       "ceres"},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.name);
    PoseGraph copy = graph;
    OptimizerOptions options = OptimizerOptions::FromEstimates();
    c.change(&options, &copy);
    OptimizerSummary summary;
    ASSERT_TRUE(Optimize(&copy, options, &summary).ok());
    EXPECT_EQ(summary.minimizer, c.minimizer);
    EXPECT_TRUE(summary.converged) << summary.termination;
    EXPECT_EQ(summary.ceres_report.empty(), std::string(c.minimizer) == "cairn");
  }
}

TEST(LevenbergMarquardtTest, StopsAtTheIterationLimit) {
  PoseGraph graph = SimulatedWorld(World::kSphere, 150, 5);
  OptimizerOptions options = OptimizerOptions::FromEstimates();
  options.max_iterations = 1;
  OptimizerSummary summary;
  ASSERT_TRUE(Optimize(&graph, options, &summary).ok());
  EXPECT_EQ(summary.minimizer, "cairn");
  EXPECT_EQ(summary.iterations, 1);
  EXPECT_EQ(summary.termination, "NO_CONVERGENCE");
  EXPECT_FALSE(summary.converged);
  EXPECT_LT(summary.final_chi2, summary.initial_chi2);
}

// The default stop (relative decrease below 1e-6) ends near the optimum itself: the chord step
// from the last factorization takes up the step the tolerance stopped short of. On smallGrid3D
// the defaults stopped 2.1e-8 (relative chi2) above the tightly converged optimum without it,
// above g2o's own result; with it, 1.1e-9.
TEST(LevenbergMarquardtTest, DefaultStopIsPolishedByAChordStep) {
  PoseGraph input(&testing::BuiltinRegistry());
  CAIRN_READ_DATASET_OR_SKIP("smallGrid3D.g2o", &input);
  PoseGraph defaults = input, tight = input;
  OptimizerSummary default_summary, tight_summary;
  ASSERT_TRUE(Optimize(&defaults, OptimizerOptions(), &default_summary).ok());
  OptimizerOptions tight_options;
  tight_options.function_tolerance = 1e-14;
  tight_options.gradient_tolerance = 1e-14;
  tight_options.parameter_tolerance = 1e-14;
  ASSERT_TRUE(Optimize(&tight, tight_options, &tight_summary).ok());
  EXPECT_EQ(default_summary.minimizer, "cairn");
  EXPECT_TRUE(default_summary.converged) << default_summary.termination;
  EXPECT_LT(default_summary.iterations, tight_summary.iterations);
  EXPECT_EQ(default_summary.linear_solves, default_summary.iterations + 1);
  EXPECT_GE(default_summary.final_chi2, tight_summary.final_chi2 * (1.0 - 1e-12));
  EXPECT_LT(default_summary.final_chi2, tight_summary.final_chi2 * (1.0 + 5e-9))
      << "tight optimum " << tight_summary.final_chi2;
}

// A cost that turns non-finite away from its start: the first step's candidate is rejected
// (the trust region shrinks) until the solve gives up on the region, never accepting it.
struct FiniteOnlyAtStart {
  template <typename T>
  bool operator()(const T* x, T* residual) const {
    for (int k = 0; k < 3; ++k) residual[k] = x[k];
    if (x[0] != T(0.0)) residual[0] = T(std::numeric_limits<double>::quiet_NaN());
    return true;
  }
};

// A cost that is non-finite from the start: Optimize fails and the estimates stay as they were.
struct NeverFinite {
  template <typename T>
  bool operator()(const T* x, T* residual) const {
    for (int k = 0; k < 3; ++k) residual[k] = x[k] * T(std::numeric_limits<double>::infinity());
    return true;
  }
};

template <typename Error>
FactorType UnaryTestType(const char* tag) {
  FactorType type;
  type.name = tag;
  type.tag = tag;
  type.vertex_types = {kVertexSE2Tag};
  type.is_absolute = true;
  type.measurement_size = 3;
  type.error_size = 3;
  type.make_cost = [](const Factor&) -> std::unique_ptr<ceres::CostFunction> {
    return std::make_unique<ceres::AutoDiffCostFunction<Error, 3, 3>>(new Error);
  };
  return type;
}

TEST(LevenbergMarquardtTest, NonFiniteCostsFailOrAreNeverStepped) {
  FactorRegistry registry;
  ASSERT_TRUE(RegisterBuiltinFactors(&registry).ok());
  ASSERT_TRUE(registry.Register(UnaryTestType<NeverFinite>("TEST_NEVER_FINITE")).ok());
  ASSERT_TRUE(registry.Register(UnaryTestType<FiniteOnlyAtStart>("TEST_FINITE_AT_START")).ok());
  const std::string two_poses =
      "VERTEX_SE2 0 0 0 0\nVERTEX_SE2 1 3 1 0.4\nFIX 0\nEDGE_SE2 0 1 1 0 0 1 0 0 1 0 1\n";
  {
    PoseGraph graph(&registry);
    ASSERT_TRUE(
        testing::ReadText(two_poses + "TEST_NEVER_FINITE 1 1 0 0 1 0 0 1 0 1\n", &graph).ok());
    const PoseGraph before = graph;
    OptimizerSummary summary;
    const Status status = Optimize(&graph, OptimizerOptions::FromEstimates(), &summary);
    EXPECT_EQ(status.code(), Status::Code::kInternal);
    EXPECT_THAT(status.message(), HasSubstr("not finite"));
    for (size_t v = 0; v < graph.vertices().size(); ++v) {
      EXPECT_EQ(graph.vertices()[v].estimate, before.vertices()[v].estimate) << "vertex " << v;
    }
  }
  {
    // Vertex 1 sits at x = 0, the only x where the test cost is finite.
    PoseGraph graph(&registry);
    ASSERT_TRUE(testing::ReadText("VERTEX_SE2 0 0 0 0\nVERTEX_SE2 1 0 1 0.4\nFIX 0\n"
                                  "EDGE_SE2 0 1 1 0 0 1 0 0 1 0 1\n"
                                  "TEST_FINITE_AT_START 1 1 0 0 1 0 0 1 0 1\n",
                                  &graph)
                    .ok());
    OptimizerSummary summary;
    ASSERT_TRUE(Optimize(&graph, OptimizerOptions::FromEstimates(), &summary).ok());
    EXPECT_EQ(summary.minimizer, "cairn");
    for (const IterationRecord& record : summary.trace) {
      if (record.iteration > 0) {
        EXPECT_FALSE(record.step_accepted) << record.iteration;
      }
    }
    EXPECT_EQ(graph.FindVertex(1)->estimate[0], 0.0);  // never moved off its finite start
    EXPECT_DOUBLE_EQ(summary.final_chi2, summary.initial_chi2);
    // Each rejected step shrinks the region until the step falls below the parameter tolerance
    // (or the region below Ceres' minimum): a rejected candidate is not an invalid step.
    EXPECT_EQ(summary.termination, "CONVERGENCE");
    EXPECT_GT(summary.iterations, 1);
  }
}

// Ceres' bound on the trust region holds for both minimizers; several threads go to Ceres.
TEST(LevenbergMarquardtTest, RefusesAnUnboundedRegionAndHandsThreadsToCeres) {
  PoseGraph graph = SimulatedWorld(World::kManhattan, 40, 2);
  for (double radius : {std::numeric_limits<double>::infinity(), 2e16, 0.0, -1.0}) {
    OptimizerOptions options = OptimizerOptions::FromEstimates();
    options.initial_trust_region_radius = radius;
    OptimizerSummary summary;
    EXPECT_EQ(Optimize(&graph, options, &summary).code(), Status::Code::kInvalidArgument) << radius;
  }
  OptimizerOptions options = OptimizerOptions::FromEstimates();
  options.num_threads = 2;
  OptimizerSummary summary;
  ASSERT_TRUE(Optimize(&graph, options, &summary).ok());
  EXPECT_EQ(summary.minimizer, "ceres");
}

TEST(LevenbergMarquardtTest, MinimizerNamesRoundTrip) {
  testing::ExpectNamesRoundTrip(
      &ParseMinimizer, &MinimizerName,
      {OptimizerOptions::Minimizer::kAuto, OptimizerOptions::Minimizer::kCeres}, "native");
}

}  // namespace
}  // namespace cairn
