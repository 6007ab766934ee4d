#include "cairn/analysis/fisher_information.h"

#include <cmath>
#include <sstream>

#include "builtin_test_util.h"
#include "cairn/analysis/tree_connectivity.h"
#include "cairn/solvers/optimizer.h"
#include "cairn/toolkit/simulation.h"
#include "gtest/gtest.h"

namespace cairn {
namespace {

// A cycle of n poses all at the origin with identity measurements: the translation rows do not
// depend on the rotations (zero edge lengths), so the exact FIM is blockdiag(L_t (x) I, L_r (x) I)
// and approximation, bounds and exact log-det coincide. This pins the tangent convention: for
// SE3 the rotation weight read from the q.vec() information is the weight per Ceres delta.
std::string ZeroLengthCycle(bool se3, int n, double wt, double wr) {
  std::ostringstream text;
  for (int i = 0; i < n; ++i) {
    text << (se3 ? "VERTEX_SE3:QUAT " : "VERTEX_SE2 ") << i
         << (se3 ? " 0 0 0 0 0 0 1\n" : " 0 0 0\n");
  }
  for (int i = 0; i < n; ++i) {
    const int j = (i + 1) % n;
    if (se3) {
      text << "EDGE_SE3:QUAT " << i << " " << j << " 0 0 0 0 0 0 1 " << wt << " 0 0 0 0 0 " << wt
           << " 0 0 0 0 " << wt << " 0 0 0 " << wr << " 0 0 " << wr << " 0 " << wr << "\n";
    } else {
      text << "EDGE_SE2 " << i << " " << j << " 0 0 0 " << wt << " 0 0 " << wt << " 0 " << wr
           << "\n";
    }
  }
  return text.str();
}

// D-optimality (geometric-mean weights) of `graph`: its approximation is `expected`, and the
// exact log-det, over `free_coordinates`, agrees with it to `tolerance`.
DOptimality ExpectExactDOptimality(const PoseGraph& graph, double expected, int free_coordinates,
                                   double tolerance) {
  DOptimality d;
  EXPECT_TRUE(ComputeDOptimality(graph, WeightRule::kGeometricMean, &d).ok());
  EXPECT_NEAR(d.approximation, expected, 1e-9);
  double exact = 0.0;
  int dim = 0;
  EXPECT_TRUE(ComputeExactFisherLogDeterminant(graph, &exact, &dim).ok());
  EXPECT_EQ(dim, free_coordinates);
  EXPECT_NEAR(exact, d.approximation, tolerance);
  return d;
}

TEST(FisherInformation, ZeroLengthCycleSE2IsExactlyTheLaplacianModel) {
  const PoseGraph graph = testing::GraphFromText(ZeroLengthCycle(false, 6, 4.0, 9.0));
  // Reduced cycle Laplacian with weight w: det = n w^(n-1).
  const double tau_t = std::log(6.0) + 5 * std::log(4.0), tau_r = std::log(6.0) + 5 * std::log(9.0);
  const DOptimality d = ExpectExactDOptimality(graph, 2 * tau_t + tau_r, 15, 1e-8);
  EXPECT_NEAR(d.lower, d.approximation, 1e-9);
  EXPECT_NEAR(d.upper, d.approximation, 1e-9);
}

TEST(FisherInformation, ZeroLengthCycleSE3UsesCeresHalfAngleTangent) {
  const PoseGraph graph = testing::GraphFromText(ZeroLengthCycle(true, 5, 2.0, 50.0));
  const double tau_t = std::log(5.0) + 4 * std::log(2.0),
               tau_r = std::log(5.0) + 4 * std::log(50.0);
  ExpectExactDOptimality(graph, 3 * tau_t + 3 * tau_r, 24, 1e-7);
}

// SE2: the bounds hold exactly (edge_weights.h) for any estimate; here at the optimum of a
// simulated city-block graph with loops.
TEST(FisherInformation, SE2BoundsSandwichTheExactLogDet) {
  PoseGraph graph(&testing::BuiltinRegistry());
  SimulationOptions options;
  options.world = World::kManhattan;
  options.pose_count = 120;
  options.seed = 5;
  ASSERT_TRUE(Simulate(options, &graph, nullptr).ok());
  OptimizerSummary summary;
  ASSERT_TRUE(Optimize(&graph, OptimizerOptions(), &summary).ok());
  DOptimality d;
  ASSERT_TRUE(ComputeDOptimality(graph, WeightRule::kGeometricMean, &d).ok());
  double exact = 0.0;
  ASSERT_TRUE(ComputeExactFisherLogDeterminant(graph, &exact, nullptr).ok());
  EXPECT_LE(d.lower, exact + 1e-6);
  EXPECT_GE(d.upper, exact - 1e-6);
  EXPECT_LE(d.lower, d.approximation + 1e-9);
  EXPECT_EQ(d.dimension, 3 * 119);
}

// SE3: the upper bound is rigorous too (the q.vec() rows' Jacobian is M R with M^T M <= I, so
// they add at most the Laplacian model's rotation term); the lower bound holds to first order
// (M^T M >= q_w^2 I). Both checked on simulated SE3 graphs at the optimum.
TEST(FisherInformation, SE3BoundsSandwichTheExactLogDet) {
  for (World world : {World::kSphere, World::kGarage}) {
    PoseGraph graph(&testing::BuiltinRegistry());
    SimulationOptions options;
    options.world = world;
    options.pose_count = world == World::kGarage ? 150 : 100;
    options.rotation_sigma = 0.05;
    options.seed = 3;
    const Status simulated = Simulate(options, &graph, nullptr);
    ASSERT_TRUE(simulated.ok()) << simulated.message();
    OptimizerSummary summary;
    ASSERT_TRUE(Optimize(&graph, OptimizerOptions(), &summary).ok());
    DOptimality d;
    ASSERT_TRUE(ComputeDOptimality(graph, WeightRule::kGeometricMean, &d).ok());
    double exact = 0.0;
    int dim = 0;
    ASSERT_TRUE(ComputeExactFisherLogDeterminant(graph, &exact, &dim).ok());
    EXPECT_EQ(dim, d.dimension);
    EXPECT_LE(d.lower, exact) << WorldName(world);
    EXPECT_GE(d.upper, exact) << WorldName(world);
    const double rounding =
        1e-12 * std::abs(d.approximation);  // equal weights: lower == approximation
    EXPECT_LE(d.lower, d.approximation + rounding);
    EXPECT_GE(d.upper, d.approximation - rounding);
    // The coupling term matters here: the approximation is strictly below the exact value.
    EXPECT_LT(d.approximation, exact) << WorldName(world);
  }
}

// Two components: each has its gauge vertex held, so J^T J is regular; D-opt refuses the
// disconnected graph instead.
TEST(FisherInformation, DisconnectedGraphHasAnExactValueButNoApproximation) {
  PoseGraph graph = testing::GraphFromText(
      "VERTEX_SE2 0 0 0 0\nVERTEX_SE2 1 1 0 0\nVERTEX_SE2 2 2 0 0\nVERTEX_SE2 3 3 0 0\n"
      "EDGE_SE2 0 1 1 0 0 1 0 0 1 0 1\nEDGE_SE2 2 3 1 0 0 1 0 0 1 0 1\n");
  double exact = 0.0;
  EXPECT_TRUE(ComputeExactFisherLogDeterminant(graph, &exact, nullptr).ok());
  DOptimality d;
  EXPECT_EQ(ComputeDOptimality(graph, WeightRule::kGeometricMean, &d).code(),
            Status::Code::kFailedPrecondition);
}

// Position priors on two coincident vertices: Optimize holds nothing (two position priors anchor
// an SE2 graph), but the common rotation about that point is unobservable. The exact FIM is
// singular and the Laplacian model has no rotation reference; both say so.
TEST(FisherInformation, SingularFimIsAStatus) {
  PoseGraph graph = testing::GraphFromText(
      "VERTEX_SE2 0 0 0 0\nVERTEX_SE2 1 0 0 0\n"
      "EDGE_SE2 0 1 0 0 0 1 0 0 1 0 1\n"
      "EDGE_PRIOR_SE2_XY 0 0 0 1 0 1\nEDGE_PRIOR_SE2_XY 1 0 0 1 0 1\n");
  double exact = 0.0;
  Status status = ComputeExactFisherLogDeterminant(graph, &exact, nullptr);
  testing::ExpectError(status, Status::Code::kFailedPrecondition, "singular");
  DOptimality d;
  status = ComputeDOptimality(graph, WeightRule::kGeometricMean, &d);
  testing::ExpectError(status, Status::Code::kFailedPrecondition, "position priors");
}

}  // namespace
}  // namespace cairn
