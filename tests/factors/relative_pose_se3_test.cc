// EDGE_SE3:QUAT cost: residuals equal g2o's error [t, q.vec()] with q.w >= 0 (computed here with
// Eigen isometries) weighted by the upper Cholesky factor of a non-diagonal information;
// Jacobians checked with ceres::GradientChecker through SE3Manifold at many random states,
// including states where the raw error quaternion has w < 0. Both the direct maker and the
// registry path.
#include "cairn/factors/relative_pose_se3.h"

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
#include "cairn/factors/relative_pose_se3_error.h"
#include "cost_test_util.h"
#include "gtest/gtest.h"

namespace cairn {
namespace {

using testing::RandomQuaternion;
using testing::Uniform;
using testing::Matrix6d;
using testing::Vector6d;

struct State {
  double a[7], b[7], z[7];
  Matrix6d information;
};

// Xb = Xa * Z * E with an error rotation of up to ~2.6 rad (|w| of the error stays >= 0.26,
// away from the sign flip), and random quaternion signs for a, b and z.
State RandomState(std::mt19937* rng) {
  State s;
  const SE3 xa(testing::RandomVector3(rng, 20), RandomQuaternion(rng));
  const SE3 z(testing::RandomVector3(rng, 3), RandomQuaternion(rng));
  const Eigen::Vector3d axis = testing::RandomVector3(rng, 1).normalized();
  const SE3 e(testing::RandomVector3(rng, 0.5),
              Eigen::Quaterniond(Eigen::AngleAxisd(Uniform(rng, 0, 2.6), axis)));
  const SE3 xb = xa * z * e;
  xa.ToArray(s.a);
  xb.ToArray(s.b);
  z.ToArray(s.z);
  testing::RandomizeQuaternionSigns(rng, {s.a + 3, s.b + 3, s.z + 3});
  s.information = testing::RandomInformation(6, rng, 3.0);
  return s;
}

// w of qz^-1 * qa^-1 * qb as stored, before the sign convention.
double RawErrorW(const State& s) {
  const Eigen::Quaterniond qa(s.a[6], s.a[3], s.a[4], s.a[5]);
  const Eigen::Quaterniond qb(s.b[6], s.b[3], s.b[4], s.b[5]);
  const Eigen::Quaterniond qz(s.z[6], s.z[3], s.z[4], s.z[5]);
  return (qz.conjugate() * qa.conjugate() * qb).w();
}

Eigen::VectorXd Residual(const ceres::CostFunction& cost, const State& s) {
  return testing::Residual(cost, {s.a, s.b});
}

void ExpectMatchesG2o(const ceres::CostFunction& cost, const State& s) {
  ASSERT_EQ(cost.num_residuals(), 6);
  ASSERT_EQ(cost.parameter_block_sizes(), (std::vector<int32_t>{7, 7}));
  const Vector6d e = testing::G2oErrorSE3(s.a, s.b, s.z);
  const Eigen::VectorXd r = Residual(cost, s);
  testing::ExpectWeightedError(r, e, s.information);
  EXPECT_NEAR(r.squaredNorm(), e.dot(s.information * e), 1e-9 * (1.0 + e.dot(s.information * e)));
}

void ExpectJacobiansMatchNumeric(const ceres::CostFunction& cost, const State& s) {
  const SE3Manifold manifold;
  testing::ExpectJacobiansMatchNumeric(cost, {&manifold, &manifold}, {s.a, s.b});
}

TEST(RelativePoseSE3Test, ResidualsAndJacobiansAtRandomStates) {
  int negative_w = 0;
  testing::ForEachTrial(31337, 60, [&](std::mt19937* rng, int /*trial*/) {
    const State s = RandomState(rng);
    if (RawErrorW(s) < 0) ++negative_w;
    const std::unique_ptr<ceres::CostFunction> cost =
        MakeRelativePoseSE3Cost(SE3::FromArray(s.z), s.information);
    ExpectMatchesG2o(*cost, s);
    ExpectJacobiansMatchNumeric(*cost, s);
  });
  EXPECT_GE(negative_w, 15);  // the w < 0 branch was exercised
}

TEST(RelativePoseSE3Test, RegistryPathGivesTheSameCost) {
  const FactorType* type = testing::BuiltinRegistry().Find(kRelativePoseSE3Tag);
  ASSERT_NE(type, nullptr);
  testing::ForEachTrial(99, 50, [&](std::mt19937* rng, int /*trial*/) {
    const State s = RandomState(rng);
    const std::unique_ptr<ceres::CostFunction> cost = type->make_cost(
        MakeFactor(kRelativePoseSE3Tag, {0, 1}, std::vector<double>(s.z, s.z + 7), s.information));
    ASSERT_NE(cost, nullptr);
    ExpectMatchesG2o(*cost, s);
    ExpectJacobiansMatchNumeric(*cost, s);
    const std::unique_ptr<ceres::CostFunction> direct =
        MakeRelativePoseSE3Cost(SE3::FromArray(s.z), s.information);
    EXPECT_EQ(Residual(*cost, s), Residual(*direct, s));
  });
}

TEST(RelativePoseSE3Test, ResidualDoesNotDependOnQuaternionSigns) {
  std::mt19937 rng(4);
  for (int trial = 0; trial < 30; ++trial) {
    State s = RandomState(&rng);
    const std::unique_ptr<ceres::CostFunction> cost =
        MakeRelativePoseSE3Cost(SE3::FromArray(s.z), s.information);
    const Eigen::VectorXd r = Residual(*cost, s);
    for (double* q : {s.a + 3, s.b + 3}) {
      for (int k = 0; k < 4; ++k) q[k] = -q[k];
      EXPECT_NEAR((Residual(*cost, s) - r).norm(), 0.0, 1e-12);
    }
    SE3 flipped = SE3::FromArray(s.z);
    flipped.q.coeffs() *= -1.0;
    EXPECT_NEAR((Residual(*MakeRelativePoseSE3Cost(flipped, s.information), s) - r).norm(), 0.0,
                1e-12);
  }
}

TEST(RelativePoseSE3Test, NonUnitMeasurementQuaternionIsNormalized) {
  std::mt19937 rng(6);
  const State s = RandomState(&rng);
  SE3 scaled = SE3::FromArray(s.z);
  scaled.q.coeffs() *= 3.5;
  const Eigen::VectorXd expected =
      Residual(*MakeRelativePoseSE3Cost(SE3::FromArray(s.z), s.information), s);
  EXPECT_NEAR((Residual(*MakeRelativePoseSE3Cost(scaled, s.information), s) - expected).norm(), 0.0,
              1e-12);
}

TEST(RelativePoseSE3Test, ZeroAtTheMeasurement) {
  std::mt19937 rng(8);
  const SE3 a(testing::RandomVector3(&rng, 5), RandomQuaternion(&rng));
  const SE3 z(testing::RandomVector3(&rng, 2), RandomQuaternion(&rng));
  double xa[7], xb[7];
  a.ToArray(xa);
  (a * z).ToArray(xb);
  const std::unique_ptr<ceres::CostFunction> cost =
      MakeRelativePoseSE3Cost(z, testing::RandomInformation(6, &rng, 10.0));
  EXPECT_LT(testing::Residual(*cost, {xa, xb}).cwiseAbs().maxCoeff(), 1e-12);
}

}  // namespace
}  // namespace cairn

namespace cairn {
namespace {

// The built-in cost has hand-derived Jacobians; the autodiff functor of the same error is the
// reference. They must agree on residuals and on Jacobians in the manifold's tangent space.
TEST(RelativePoseSE3Test, AnalyticCostMatchesTheAutodiffFunctor) {
  const SE3Manifold manifold;
  testing::ForEachTrial(2024, 50, [&](std::mt19937* rng, int /*trial*/) {
    const State s = RandomState(rng);
    const SE3 z = SE3::FromArray(s.z);
    const Matrix6d sqrt_information = s.information.llt().matrixU();
    const std::unique_ptr<ceres::CostFunction> analytic = MakeRelativePoseSE3Cost(z, s.information);
    const ceres::AutoDiffCostFunction<RelativePoseSE3Error, 6, 7, 7> autodiff(
        new RelativePoseSE3Error(z.t, z.q.normalized(), sqrt_information));
    testing::ExpectCostsAgree(*analytic, autodiff, {s.a, s.b}, {&manifold, &manifold}, 1e-9, 1e-8);
  });
}

}  // namespace
}  // namespace cairn
