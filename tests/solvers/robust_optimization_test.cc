// Robust kernels in the optimizer: on a simulated graph with planted wrong loop closures, each
// kernel on the loop closures keeps the trajectory near the outlier-free optimum where the plain
// squared loss is dragged away; chi2 is reported without kernels, the objective with them.
#include <cmath>

#include "builtin_test_util.h"
#include "cairn/core/robust_kernel.h"
#include "cairn/solvers/optimizer.h"
#include "cairn/toolkit/simulation.h"
#include "cairn/toolkit/trajectory.h"
#include "cairn/toolkit/trajectory_evaluation.h"
#include "gtest/gtest.h"

namespace cairn {
namespace {

using testing::BuiltinRegistry;

double AteRmse(const PoseGraph& estimate, const PoseGraph& reference) {
  std::vector<PosePair> pairs;
  EXPECT_TRUE(
      AssociateById(TrajectoryFromGraph(estimate), TrajectoryFromGraph(reference), &pairs).ok());
  AteResult ate;
  EXPECT_TRUE(ComputeAte(pairs, AlignmentType::kSE3, &ate).ok());
  return ate.statistics.rmse;
}

// A simulated graph with 20% planted loop closures and the outlier-free optimum.
struct CorruptedGraph {
  PoseGraph corrupted{&BuiltinRegistry()};
  PoseGraph reference{&BuiltinRegistry()};  // the graph without outliers, optimized
  SimulatedGraph truth;
};

void MakeCorruptedGraph(CorruptedGraph* out) {
  SimulationOptions simulation;
  simulation.world = World::kManhattan;
  simulation.pose_count = 400;
  simulation.seed = 4;
  ASSERT_TRUE(Simulate(simulation, &out->reference, nullptr).ok());
  simulation.outlier_ratio = 0.2;
  ASSERT_TRUE(Simulate(simulation, &out->corrupted, &out->truth).ok());
  ASSERT_GT(out->truth.outlier_factors.size(), 20u);
  OptimizerSummary summary;
  ASSERT_TRUE(Optimize(&out->reference, OptimizerOptions(), &summary).ok());
}

// Started at the outlier-free optimum, the squared loss is dragged away by the outliers; each
// kernel's minimum stays there (the kernels differ in their basin, tested below, not here).
// Width 3: about the square root of the 95% chi2 quantile of a 3-dof inlier (7.8), so inliers
// keep their weight; at width 1 Tukey drops many true loop closures too (0.36 m off here).
constexpr double kWidth = 3.0;
TEST(RobustOptimizationTest, EachKernelKeepsTheOutlierFreeOptimum) {
  CorruptedGraph data;
  MakeCorruptedGraph(&data);
  const auto optimize_from_reference = [&](const RobustKernel& kernel, OptimizerSummary* summary) {
    PoseGraph graph = data.corrupted;
    for (const Vertex& vertex : data.reference.vertices()) {
      EXPECT_TRUE(graph.SetEstimate(vertex.id, vertex.estimate.data()).ok());
    }
    EXPECT_TRUE(SetLoopClosureRobustKernels(kernel, &graph, nullptr).ok());
    EXPECT_TRUE(Optimize(&graph, OptimizerOptions(), summary).ok());
    return AteRmse(graph, data.reference);
  };
  OptimizerSummary summary;
  const double plain_error = optimize_from_reference(RobustKernel(), &summary);
  EXPECT_GT(plain_error, 0.1);  // metres
  for (RobustKernel::Type type : {RobustKernel::Type::kHuber, RobustKernel::Type::kCauchy,
                                  RobustKernel::Type::kTukey, RobustKernel::Type::kDcs}) {
    SCOPED_TRACE(RobustKernelTypeName(type));
    const double error = optimize_from_reference({type, kWidth}, &summary);
    // Huber only bounds the outliers' pull (linear growth); the redescending kernels cancel it.
    EXPECT_LT(error, (type == RobustKernel::Type::kHuber ? 0.9 : 0.05) * plain_error);
    // The objective is the robustified sum, below the plain chi2 with outliers down-weighted.
    EXPECT_LT(summary.final_objective, summary.final_chi2);
  }
}

// From the odometry guess, DCS recovers the outlier-free map where the squared loss does not.
// With Phi = 1 (width 1) the true loop closures of this 3-dof graph (chi2 ~ 3 each) are
// down-weighted too while the guess is far off, and the solve stops in a nearby minimum
// (0.51 m off); width 3 recovers.
TEST(RobustOptimizationTest, DcsRecoversFromTheOdometryGuess) {
  CorruptedGraph data;
  MakeCorruptedGraph(&data);
  OptimizerSummary summary;
  PoseGraph plain = data.corrupted;
  ASSERT_TRUE(Optimize(&plain, OptimizerOptions(), &summary).ok());
  const double plain_error = AteRmse(plain, data.reference);

  PoseGraph graph = data.corrupted;
  int count = 0;
  ASSERT_TRUE(SetLoopClosureRobustKernels({RobustKernel::Type::kDcs, kWidth}, &graph, &count).ok());
  EXPECT_EQ(static_cast<size_t>(count),
            data.truth.loop_closures + data.truth.outlier_factors.size());
  ASSERT_TRUE(Optimize(&graph, OptimizerOptions(), &summary).ok());
  EXPECT_LT(AteRmse(graph, data.reference), 0.1 * plain_error) << "plain " << plain_error;
  double chi2 = 0;
  ASSERT_TRUE(ComputeChi2(graph, &chi2).ok());
  EXPECT_DOUBLE_EQ(summary.final_chi2, chi2);  // chi2 is reported without the kernels
}

TEST(RobustOptimizationTest, WithoutKernelsObjectiveIsChi2) {
  SimulationOptions simulation;
  simulation.pose_count = 60;
  PoseGraph graph(&BuiltinRegistry());
  ASSERT_TRUE(Simulate(simulation, &graph, nullptr).ok());
  OptimizerSummary summary;
  ASSERT_TRUE(Optimize(&graph, OptimizerOptions(), &summary).ok());
  EXPECT_EQ(summary.final_objective, summary.final_chi2);
  EXPECT_EQ(summary.initial_objective, summary.initial_chi2);
}

TEST(RobustOptimizationTest, KernelsGoOnLoopClosuresOnlyAndBadWidthsAreRejected) {
  PoseGraph graph = testing::GraphFromText(
      "VERTEX_SE2 0 0 0 0\nVERTEX_SE2 1 1 0 0\nVERTEX_SE2 2 2 0 0\n"
      "EDGE_SE2 0 1 1 0 0 1 0 0 1 0 1\nEDGE_SE2 1 2 1 0 0 1 0 0 1 0 1\n"
      "EDGE_SE2 0 2 2 0 0 1 0 0 1 0 1\n");
  int count = 0;
  ASSERT_TRUE(SetLoopClosureRobustKernels({RobustKernel::Type::kHuber, 2.0}, &graph, &count).ok());
  EXPECT_EQ(count, 1);
  EXPECT_EQ(graph.factors()[0].robust.type, RobustKernel::Type::kNone);
  EXPECT_EQ(graph.factors()[1].robust.type, RobustKernel::Type::kNone);
  EXPECT_EQ(graph.factors()[2].robust.type, RobustKernel::Type::kHuber);
  EXPECT_EQ(graph.factors()[2].robust.width, 2.0);
  EXPECT_FALSE(
      SetLoopClosureRobustKernels({RobustKernel::Type::kHuber, -1.0}, &graph, &count).ok());
  EXPECT_FALSE(graph.SetRobustKernel(3, {RobustKernel::Type::kDcs, 1.0}).ok());
  EXPECT_EQ(graph.factors()[2].robust.width, 2.0);
}

}  // namespace
}  // namespace cairn
