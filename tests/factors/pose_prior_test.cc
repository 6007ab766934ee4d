// EDGE_PRIOR_SE2 / EDGE_SE3_PRIOR costs: residuals equal g2o's error of Z^-1 * X (computed here
// with Eigen isometries) weighted by the upper Cholesky factor of a non-diagonal information;
// Jacobians checked with ceres::GradientChecker through SE2Manifold / SE3Manifold at many random
// states, including heading differences across +-pi and error quaternions with w < 0. Both the
// direct makers and the registry path.
#include "cairn/factors/pose_prior.h"

#include <cmath>
#include <memory>
#include <random>
#include <vector>

#include <ceres/cost_function.h>

#include "cairn/core/factor.h"
#include "cairn/core/manifolds.h"
#include "cairn/core/pose.h"
#include "cost_test_util.h"
#include "gtest/gtest.h"
#include "test_util.h"

namespace cairn {
namespace {

using testing::RandomQuaternion;
using testing::Uniform;
using testing::Matrix6d;
using testing::Vector6d;

// g2o's EdgeSE2Prior / EdgeSE3Prior (identity offset) error: that of Z^-1 * X, the relative-pose
// error [t, wrap(theta)] / [t, q.vec()] (q.w >= 0) of X seen from the origin.
Eigen::Vector3d G2oPriorErrorSE2(const double* x, const double* z) {
  const double origin[3] = {0, 0, 0};
  return testing::G2oErrorSE2(origin, x, z);
}

Vector6d G2oPriorErrorSE3(const double* x, const double* z) {
  const double origin[7] = {0, 0, 0, 0, 0, 0, 1};
  return testing::G2oErrorSE3(origin, x, z);
}

void ExpectJacobiansMatchNumeric(const ceres::CostFunction& cost, const ceres::Manifold& manifold,
                                 const double* x, double relative_step) {
  testing::ExpectJacobiansMatchNumeric(cost, {&manifold}, {x}, relative_step);
}

Eigen::VectorXd Residual(const ceres::CostFunction& cost, const double* x) {
  return testing::Residual(cost, {x});
}

// ---------------------------------------------------------------------------------------------
// SE2.

struct StateSE2 {
  double x[3], z[3];
  Eigen::Matrix3d information;
};

// X = Z * E with a random error E; every third trial puts theta_x - theta_z across +-pi.
StateSE2 RandomStateSE2(std::mt19937* rng, int trial) {
  StateSE2 s;
  s.z[0] = Uniform(rng, -50, 50);
  s.z[1] = Uniform(rng, -50, 50);
  s.z[2] = Uniform(rng, -M_PI, M_PI);
  double error_angle = Uniform(rng, -2.5, 2.5);
  if (trial % 3 == 1) {
    s.z[2] = (trial % 2 == 0 ? 1 : -1) * (M_PI - Uniform(rng, 1e-3, 0.05));
    error_angle = (trial % 2 == 0 ? 1 : -1) * Uniform(rng, 0.1, 0.5);  // X's angle wraps
  }
  const SE2 x = SE2::FromArray(s.z) * SE2(Uniform(rng, -2, 2), Uniform(rng, -2, 2), error_angle);
  x.ToArray(s.x);
  s.information = testing::RandomInformation(3, rng, 3.0);
  return s;
}

void ExpectMatchesG2oSE2(const ceres::CostFunction& cost, const StateSE2& s) {
  ASSERT_EQ(cost.num_residuals(), 3);
  ASSERT_EQ(cost.parameter_block_sizes(), (std::vector<int32_t>{3}));
  testing::ExpectWeightedError(Residual(cost, s.x), G2oPriorErrorSE2(s.x, s.z), s.information);
}

TEST(PosePriorSE2Test, ResidualsAndJacobiansAtRandomStates) {
  const SE2Manifold manifold;
  int across_pi = 0;
  testing::ForEachTrial(41, 60, [&](std::mt19937* rng, int trial) {
    const StateSE2 s = RandomStateSE2(rng, trial);
    if (std::abs(s.x[2] - s.z[2]) > M_PI) ++across_pi;
    const std::unique_ptr<ceres::CostFunction> cost =
        MakePosePriorSE2Cost(SE2::FromArray(s.z), s.information);
    ExpectMatchesG2oSE2(*cost, s);
    ExpectJacobiansMatchNumeric(*cost, manifold, s.x, 1e-4);
  });
  EXPECT_GE(across_pi, 10);  // the wrap was exercised
}

TEST(PosePriorSE2Test, RegistryPathGivesTheSameCost) {
  const FactorType* type =
      testing::RegisteredPriorType(kPosePriorSE2Tag, kVertexSE2Tag, /*position_only=*/false);
  ASSERT_NE(type, nullptr);
  const SE2Manifold manifold;
  testing::ForEachTrial(42, 30, [&](std::mt19937* rng, int trial) {
    const StateSE2 s = RandomStateSE2(rng, trial);
    const std::unique_ptr<ceres::CostFunction> cost =
        type->make_cost(MakeFactor(kPosePriorSE2Tag, {4}, {s.z[0], s.z[1], s.z[2]}, s.information));
    ASSERT_NE(cost, nullptr);
    ExpectMatchesG2oSE2(*cost, s);
    ExpectJacobiansMatchNumeric(*cost, manifold, s.x, 1e-4);
  });
}

TEST(PosePriorSE2Test, ZeroAtTheMeasurementAndPeriodicInTheAngle) {
  std::mt19937 rng(1);
  double z[3] = {3.0, -2.0, 3.1};
  const std::unique_ptr<ceres::CostFunction> cost =
      MakePosePriorSE2Cost(SE2::FromArray(z), testing::RandomInformation(3, &rng));
  EXPECT_LT(Residual(*cost, z).norm(), 1e-14);
  double shifted[3] = {3.0, -2.0, 3.1 - 4 * M_PI};
  EXPECT_LT(Residual(*cost, shifted).norm(), 1e-12);
}

// ---------------------------------------------------------------------------------------------
// SE3.

struct StateSE3 {
  double x[7], z[7];
  Matrix6d information;
};

// X = Z * E with an error rotation of up to ~2.6 rad (|w| >= 0.26, away from the sign flip),
// random quaternion signs for X and Z.
StateSE3 RandomStateSE3(std::mt19937* rng) {
  StateSE3 s;
  const SE3 z(testing::RandomVector3(rng, 50), RandomQuaternion(rng));
  const Eigen::Vector3d axis = testing::RandomVector3(rng, 1).normalized();
  const SE3 e(testing::RandomVector3(rng, 2),
              Eigen::Quaterniond(Eigen::AngleAxisd(Uniform(rng, 0, 2.6), axis)));
  (z * e).ToArray(s.x);
  z.ToArray(s.z);
  testing::RandomizeQuaternionSigns(rng, {s.x + 3, s.z + 3});
  s.information = testing::RandomInformation(6, rng, 3.0);
  return s;
}

double RawErrorW(const StateSE3& s) {
  const Eigen::Quaterniond qx(s.x[6], s.x[3], s.x[4], s.x[5]);
  const Eigen::Quaterniond qz(s.z[6], s.z[3], s.z[4], s.z[5]);
  return (qz.conjugate() * qx).w();
}

void ExpectMatchesG2oSE3(const ceres::CostFunction& cost, const StateSE3& s) {
  ASSERT_EQ(cost.num_residuals(), 6);
  ASSERT_EQ(cost.parameter_block_sizes(), (std::vector<int32_t>{7}));
  testing::ExpectWeightedError(Residual(cost, s.x), G2oPriorErrorSE3(s.x, s.z), s.information);
}

TEST(PosePriorSE3Test, ResidualsAndJacobiansAtRandomStates) {
  const SE3Manifold manifold;
  int negative_w = 0;
  testing::ForEachTrial(43, 60, [&](std::mt19937* rng, int /*trial*/) {
    const StateSE3 s = RandomStateSE3(rng);
    if (RawErrorW(s) < 0) ++negative_w;
    const std::unique_ptr<ceres::CostFunction> cost =
        MakePosePriorSE3Cost(SE3::FromArray(s.z), s.information);
    ExpectMatchesG2oSE3(*cost, s);
    ExpectJacobiansMatchNumeric(*cost, manifold, s.x, 1e-2);
  });
  EXPECT_GE(negative_w, 15);  // the w < 0 branch was exercised
}

TEST(PosePriorSE3Test, RegistryPathGivesTheSameCost) {
  const FactorType* type =
      testing::RegisteredPriorType(kPosePriorSE3Tag, kVertexSE3Tag, /*position_only=*/false);
  ASSERT_NE(type, nullptr);
  const SE3Manifold manifold;
  testing::ForEachTrial(44, 30, [&](std::mt19937* rng, int /*trial*/) {
    const StateSE3 s = RandomStateSE3(rng);
    const std::unique_ptr<ceres::CostFunction> cost = type->make_cost(
        MakeFactor(kPosePriorSE3Tag, {4}, std::vector<double>(s.z, s.z + 7), s.information));
    ASSERT_NE(cost, nullptr);
    ExpectMatchesG2oSE3(*cost, s);
    ExpectJacobiansMatchNumeric(*cost, manifold, s.x, 1e-2);
  });
}

TEST(PosePriorSE3Test, MeasurementQuaternionSignAndScaleDoNotMatter) {
  std::mt19937 rng(45);
  for (int trial = 0; trial < 20; ++trial) {
    const StateSE3 s = RandomStateSE3(&rng);
    const Eigen::VectorXd expected =
        Residual(*MakePosePriorSE3Cost(SE3::FromArray(s.z), s.information), s.x);
    SE3 scaled = SE3::FromArray(s.z);
    scaled.q.coeffs() *= -2.5;
    EXPECT_NEAR((Residual(*MakePosePriorSE3Cost(scaled, s.information), s.x) - expected).norm(),
                0.0, 1e-12);
  }
}

}  // namespace
}  // namespace cairn
