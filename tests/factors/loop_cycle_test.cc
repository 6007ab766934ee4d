// LoopCycleCost: the residual equals the relative-pose error of the composed loop (computed here
// with Eigen isometries), and its Jacobians pass ceres::GradientChecker through SE2Manifold /
// SE3Manifold at random states, loops of 1..7 steps in random directions, with a reference pose
// and with the augmented-Lagrangian penalty. Also the registry path and that files cannot use it.
#include "cairn/factors/loop_cycle.h"

#include <memory>
#include <random>
#include <vector>

#include <ceres/gradient_checker.h>

#include "builtin_test_util.h"
#include "cairn/core/manifolds.h"
#include "cairn/core/pose.h"
#include "cost_test_util.h"
#include "gtest/gtest.h"

namespace cairn {
namespace {

using testing::RandomQuaternion;
using testing::Uniform;

std::vector<double> RandomBlock(VertexKind kind, std::mt19937* rng) {
  if (kind == VertexKind::kSE2)
    return {Uniform(rng, -3, 3), Uniform(rng, -3, 3), Uniform(rng, -3.1, 3.1)};
  const Eigen::Quaterniond q = RandomQuaternion(rng);
  return {
      Uniform(rng, -3, 3), Uniform(rng, -3, 3), Uniform(rng, -3, 3), q.x(), q.y(), q.z(), q.w()};
}

// err(R^-1 * prod A_i) with Eigen isometries and g2o's error convention.
Eigen::VectorXd ReferenceError(VertexKind kind, const std::vector<std::vector<double>>& blocks,
                               const std::vector<bool>& forward,
                               const std::vector<double>& reference) {
  if (kind == VertexKind::kSE2) {
    Eigen::Isometry2d p = testing::Isometry2(reference.data()).inverse();
    for (size_t i = 0; i < blocks.size(); ++i) {
      const Eigen::Isometry2d y = testing::Isometry2(blocks[i].data());
      p = p * (forward[i] ? y : y.inverse());
    }
    const double identity[3] = {0, 0, 0};
    double pose[3] = {p.translation().x(), p.translation().y(),
                      std::atan2(p.linear()(1, 0), p.linear()(0, 0))};
    return testing::G2oErrorSE2(identity, pose, identity);
  }
  Eigen::Isometry3d p = testing::Isometry3(reference.data()).inverse();
  for (size_t i = 0; i < blocks.size(); ++i) {
    const Eigen::Isometry3d y = testing::Isometry3(blocks[i].data());
    p = p * (forward[i] ? y : y.inverse());
  }
  const Eigen::Quaterniond q(p.linear());
  const double identity[7] = {0, 0, 0, 0, 0, 0, 1};
  double pose[7] = {
      p.translation().x(), p.translation().y(), p.translation().z(), q.x(), q.y(), q.z(), q.w()};
  return testing::G2oErrorSE3(identity, pose, identity);
}

void CheckAtRandomStates(VertexKind kind, uint32_t seed) {
  std::mt19937 rng(seed);
  SE2Manifold se2;
  SE3Manifold se3;
  int checked = 0;
  for (int trial = 0; trial < 60; ++trial) {
    const int n = 1 + trial % 7;
    std::vector<std::vector<double>> blocks;
    std::vector<bool> forward;
    for (int i = 0; i < n; ++i) {
      blocks.push_back(RandomBlock(kind, &rng));
      forward.push_back(Uniform(&rng, 0, 1) < 0.5);
    }
    std::vector<double> reference = RandomBlock(kind, &rng);
    // Identity reference (a loop) on SE2 only: on SE3 it makes the first block's de_t/d(rotation)
    // = -2 [R_0 t_post]x with an exact-zero diagonal, which numeric noise (1e-13) fails in
    // GradientChecker's relative test; SE3 loops are covered by the random references' R^-1 prefix.
    if (trial % 3 == 0 && kind == VertexKind::kSE2) reference = {0, 0, 0};
    LoopCycleCost cost(kind, forward, reference.data());
    const int d = TangentSize(kind);
    Eigen::VectorXd shift = Eigen::VectorXd::Zero(d);
    double scale = 1.0;
    if (trial % 4 == 1) {
      scale = 3.0;
      shift = Eigen::VectorXd::Constant(d, 0.25);
      cost.SetPenalty(scale, shift);
    }
    std::vector<const double*> parameters;
    for (const auto& block : blocks) parameters.push_back(block.data());
    Eigen::VectorXd residual(d);
    ASSERT_TRUE(cost.Evaluate(parameters.data(), residual.data(), nullptr));
    const Eigen::VectorXd expected =
        scale * (ReferenceError(kind, blocks, forward, reference) + shift);
    EXPECT_LT((residual - expected).cwiseAbs().maxCoeff(), 1e-9) << "trial " << trial;
    std::vector<const ceres::Manifold*> manifolds(
        n, kind == VertexKind::kSE2 ? static_cast<const ceres::Manifold*>(&se2) : &se3);
    // GradientChecker differentiates with Ridders' method from a step of 1e-2 |x|, which crosses
    // the error's two discontinuities when the loop is near them: the SE2 angle wrap at +-pi (a
    // 2 pi jump) and the SE3 sign choice q.w >= 0 at w = 0. Skip loops within reach of them.
    const double near_jump = kind == VertexKind::kSE2
                                 ? std::abs(expected[2] / scale - shift[2]) > 2.8
                                 : (expected.tail<3>() / scale - shift.tail<3>()).norm() > 0.95;
    if (near_jump) continue;
    ++checked;
    // SE2 blocks' angles are ambient coordinates: Ridders' first step 1e-2 |theta| is so long
    // that its estimate of d R(theta) v is off by ~h^2/6; start it at 1e-4 |theta|.
    SCOPED_TRACE("trial " + std::to_string(trial));
    const double first_step = kind == VertexKind::kSE2
                                  ? 1e-4
                                  : ceres::NumericDiffOptions().ridders_relative_initial_step_size;
    testing::ExpectJacobiansMatchNumeric(cost, manifolds, parameters, first_step);
  }
  EXPECT_GE(checked, 30);
}

TEST(LoopCycleCostTest, SE2ResidualAndJacobiansAtRandomStates) {
  CheckAtRandomStates(VertexKind::kSE2, 7);
}

TEST(LoopCycleCostTest, SE3ResidualAndJacobiansAtRandomStates) {
  CheckAtRandomStates(VertexKind::kSE3, 11);
}

TEST(LoopCycleCostTest, ConsistentLoopHasZeroError) {
  // Three poses X0, X1, X2 and the relative poses of the loop 0 -> 1 -> 2 -> 0, with the last
  // edge stored as 0 -> 2 and traversed backward.
  const SE3 x0(Eigen::Vector3d(1, 2, 3),
               Eigen::Quaterniond(Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitX())));
  const SE3 x1(Eigen::Vector3d(-1, 0, 2),
               Eigen::Quaterniond(Eigen::AngleAxisd(1.3, Eigen::Vector3d::UnitY())));
  const SE3 x2(Eigen::Vector3d(4, 1, 0),
               Eigen::Quaterniond(Eigen::AngleAxisd(-2.0, Eigen::Vector3d::UnitZ())));
  double y01[7], y12[7], y02[7];
  x0.Between(x1).ToArray(y01);
  x1.Between(x2).ToArray(y12);
  x0.Between(x2).ToArray(y02);
  LoopCycleCost cost(VertexKind::kSE3, {true, true, false});
  const double* parameters[3] = {y01, y12, y02};
  double residual[6];
  ASSERT_TRUE(cost.Evaluate(parameters, residual, nullptr));
  for (double r : residual) EXPECT_NEAR(r, 0.0, 1e-12);
}

TEST(LoopCycleCostTest, RegisteredThroughTheRegistry) {
  const FactorType* type = testing::BuiltinRegistry().Find(kLoopCycleSE2Tag);
  ASSERT_NE(type, nullptr);
  EXPECT_EQ(type->error_size, 3);
  Factor loop;
  loop.tag = kLoopCycleSE2Tag;
  loop.vertices = {0, -2};  // Y_0 forward, Y_1 backward
  loop.measurement = {0, 0, 0};
  const std::unique_ptr<ceres::CostFunction> cost = type->make_cost(loop);
  ASSERT_NE(dynamic_cast<LoopCycleCost*>(cost.get()), nullptr);
  EXPECT_EQ(cost->parameter_block_sizes().size(), 2u);
  // Two parallel edges with the same relative pose close the loop.
  const double y[3] = {1.0, -2.0, 0.5};
  const double* parameters[2] = {y, y};
  double residual[3];
  ASSERT_TRUE(cost->Evaluate(parameters, residual, nullptr));
  for (double r : residual) EXPECT_NEAR(r, 0.0, 1e-12);
  // Not a file factor.
  PoseGraph graph(&testing::BuiltinRegistry());
  const Status status = testing::ReadText("VERTEX_SE2 0 0 0 0\nLOOP_CYCLE_SE2 0 0 0 0\n", &graph);
  EXPECT_FALSE(status.ok());
  EXPECT_NE(status.message().find("cycle-space constraint"), std::string::npos) << status.message();
}

}  // namespace
}  // namespace cairn
