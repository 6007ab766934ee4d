// EDGE_SE2 cost: residuals equal g2o's error (computed here with Eigen isometries) weighted by
// the upper Cholesky factor of a non-diagonal information; Jacobians checked with
// ceres::GradientChecker through SE2Manifold at many random states, including angle
// differences across +-pi and errors near +-pi. Both the direct maker and the registry path.
#include "cairn/factors/relative_pose_se2.h"

#include <cmath>
#include <memory>
#include <random>
#include <vector>

#include <ceres/autodiff_cost_function.h>
#include <Eigen/Cholesky>

#include "builtin_test_util.h"
#include "cairn/core/factor.h"
#include "cairn/core/manifolds.h"
#include "cairn/core/pose.h"
#include "cairn/factors/relative_pose_se2_error.h"
#include "cost_test_util.h"
#include "gtest/gtest.h"

namespace cairn {
namespace {

using testing::Uniform;

struct State {
  double a[3], b[3], z[3];
  Eigen::Matrix3d information;
};

// Xb = Xa * Z * E with a random error E, so the error angle is known to stay off the wrap.
State RandomState(std::mt19937* rng, int trial) {
  State s;
  s.a[0] = Uniform(rng, -20, 20);
  s.a[1] = Uniform(rng, -20, 20);
  s.a[2] = Uniform(rng, -M_PI, M_PI);
  s.z[0] = Uniform(rng, -3, 3);
  s.z[1] = Uniform(rng, -3, 3);
  s.z[2] = Uniform(rng, -M_PI, M_PI);
  double error_angle = Uniform(rng, -2.5, 2.5);
  switch (trial % 5) {
    case 1:  // the raw angle difference b - a is close to +-pi
      s.z[2] = (trial % 2 == 0 ? 1 : -1) * (M_PI - Uniform(rng, 1e-3, 2e-2));
      error_angle = Uniform(rng, -0.05, 0.05);
      break;
    case 2:  // a and b on either side of the wrap
      s.a[2] = M_PI - Uniform(rng, 1e-3, 0.1);
      s.z[2] = Uniform(rng, 0.05, 0.3);
      error_angle = Uniform(rng, -0.02, 0.02);
      break;
    case 3:  // the error itself near +-pi (but off the discontinuity)
      error_angle = (trial % 2 == 0 ? 1 : -1) * (M_PI - Uniform(rng, 0.01, 0.05));
      break;
    default:
      break;
  }
  const SE2 xb = SE2::FromArray(s.a) * SE2::FromArray(s.z) *
                 SE2(Uniform(rng, -0.5, 0.5), Uniform(rng, -0.5, 0.5), error_angle);
  xb.ToArray(s.b);
  s.information = testing::RandomInformation(3, rng, 3.0);
  return s;
}

Eigen::VectorXd Residual(const ceres::CostFunction& cost, const State& s) {
  return testing::Residual(cost, {s.a, s.b});
}

void ExpectMatchesG2o(const ceres::CostFunction& cost, const State& s) {
  ASSERT_EQ(cost.num_residuals(), 3);
  ASSERT_EQ(cost.parameter_block_sizes(), (std::vector<int32_t>{3, 3}));
  const Eigen::Vector3d e = testing::G2oErrorSE2(s.a, s.b, s.z);
  const Eigen::VectorXd r = Residual(cost, s);
  testing::ExpectWeightedError(r, e, s.information);
  EXPECT_NEAR(r.squaredNorm(), e.dot(s.information * e), 1e-9 * (1.0 + e.dot(s.information * e)));
}

void ExpectJacobiansMatchNumeric(const ceres::CostFunction& cost, const State& s) {
  const SE2Manifold manifold;
  // Ridders' first step 1e-4 |x| (not Ceres' 1e-2) keeps the probes of errors near +-pi off the
  // wrap.
  testing::ExpectJacobiansMatchNumeric(cost, {&manifold, &manifold}, {s.a, s.b}, 1e-4);
}

TEST(RelativePoseSE2Test, ResidualsAndJacobiansAtRandomStates) {
  int across_pi = 0;
  testing::ForEachTrial(2024, 60, [&](std::mt19937* rng, int trial) {
    const State s = RandomState(rng, trial);
    if (std::abs(s.b[2] - s.a[2]) > M_PI) ++across_pi;
    const std::unique_ptr<ceres::CostFunction> cost =
        MakeRelativePoseSE2Cost(SE2::FromArray(s.z), s.information);
    ExpectMatchesG2o(*cost, s);
    ExpectJacobiansMatchNumeric(*cost, s);
  });
  EXPECT_GE(across_pi, 10);  // the wrap in the angle difference was exercised
}

TEST(RelativePoseSE2Test, RegistryPathGivesTheSameCost) {
  const FactorType* type = testing::BuiltinRegistry().Find(kRelativePoseSE2Tag);
  ASSERT_NE(type, nullptr);
  testing::ForEachTrial(77, 50, [&](std::mt19937* rng, int trial) {
    const State s = RandomState(rng, trial);
    const std::unique_ptr<ceres::CostFunction> cost = type->make_cost(
        MakeFactor(kRelativePoseSE2Tag, {0, 1}, {s.z[0], s.z[1], s.z[2]}, s.information));
    ASSERT_NE(cost, nullptr);
    ExpectMatchesG2o(*cost, s);
    ExpectJacobiansMatchNumeric(*cost, s);
    const std::unique_ptr<ceres::CostFunction> direct =
        MakeRelativePoseSE2Cost(SE2::FromArray(s.z), s.information);
    EXPECT_EQ(Residual(*cost, s), Residual(*direct, s));
  });
}

TEST(RelativePoseSE2Test, ResidualIsPeriodicInTheAngles) {
  std::mt19937 rng(5);
  for (int trial = 0; trial < 20; ++trial) {
    State s = RandomState(&rng, trial);
    const std::unique_ptr<ceres::CostFunction> cost =
        MakeRelativePoseSE2Cost(SE2::FromArray(s.z), s.information);
    const Eigen::VectorXd r = Residual(*cost, s);
    s.b[2] += 2 * M_PI;
    s.a[2] -= 4 * M_PI;
    EXPECT_NEAR((Residual(*cost, s) - r).norm(), 0.0, 1e-11);
  }
}

// The built-in cost has hand-derived Jacobians; the autodiff functor of the same error is the
// reference (SE2's plus Jacobian is the identity, so ambient Jacobians must agree).
TEST(RelativePoseSE2Test, AnalyticCostMatchesTheAutodiffFunctor) {
  testing::ForEachTrial(2026, 60, [&](std::mt19937* rng, int trial) {
    const State s = RandomState(rng, trial);
    const std::unique_ptr<ceres::CostFunction> analytic =
        MakeRelativePoseSE2Cost(SE2::FromArray(s.z), s.information);
    const Eigen::Matrix3d sqrt_information = s.information.llt().matrixU();
    const ceres::AutoDiffCostFunction<RelativePoseSE2Error, 3, 3, 3> autodiff(
        new RelativePoseSE2Error(Eigen::Vector3d(s.z[0], s.z[1], s.z[2]), sqrt_information));
    testing::ExpectCostsAgree(*analytic, autodiff, {s.a, s.b}, {nullptr, nullptr}, 1e-12, 1e-12);
  });
}

TEST(RelativePoseSE2Test, ZeroAtTheMeasurement) {
  const double a[3] = {1, 2, 3.0}, z[3] = {0.5, -0.25, 0.4};
  double b[3];
  (SE2::FromArray(a) * SE2::FromArray(z)).ToArray(b);
  Eigen::Matrix3d information;
  information << 4, 1, 0.5, 1, 3, 0.2, 0.5, 0.2, 2;
  const std::unique_ptr<ceres::CostFunction> cost =
      MakeRelativePoseSE2Cost(SE2::FromArray(z), information);
  EXPECT_LT(testing::Residual(*cost, {a, b}).cwiseAbs().maxCoeff(), 1e-14);
}

}  // namespace
}  // namespace cairn
