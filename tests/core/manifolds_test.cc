// SE2Manifold and SE3Manifold: Ceres' manifold invariants at many random points and deltas,
// SE2 angles near +-pi (deltas crossing the wrap), and the Plus/Minus conventions.
#include "cairn/core/manifolds.h"

#include <cmath>
#include <random>
#include <vector>

#include <ceres/manifold_test_utils.h>

#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "test_util.h"

namespace cairn {
namespace {

using ceres::Vector;
// The matchers EXPECT_THAT_MANIFOLD_INVARIANTS_HOLD names unqualified.
using ceres::HasCorrectMinusJacobianAt;
using ceres::HasCorrectPlusJacobianAt;
using ceres::HasCorrectRightMultiplyByPlusJacobianAt;
using ceres::MinusPlusIsIdentityAt;
using ceres::MinusPlusJacobianIsIdentityAt;
using ceres::PlusMinusIsIdentityAt;
using ceres::XMinusXIsZeroAt;
using ceres::XPlusZeroIsXAt;
using testing::RandomQuaternion;
using testing::Uniform;

constexpr double kTolerance = 1e-9;

void ExpectInvariants(const ceres::Manifold& manifold, const Vector& x, const Vector& delta,
                      const Vector& y) {
  EXPECT_THAT_MANIFOLD_INVARIANTS_HOLD(manifold, x, delta, y, kTolerance);
}

Vector SE2Point(double x, double y, double theta) {
  Vector v(3);
  v << x, y, theta;
  return v;
}

Vector RandomSE2Point(std::mt19937* rng) {
  return SE2Point(Uniform(rng, -10, 10), Uniform(rng, -10, 10), Uniform(rng, -M_PI, M_PI));
}

Vector RandomSE3Point(std::mt19937* rng) {
  Vector v(7);
  const Eigen::Quaterniond q = RandomQuaternion(rng);
  v << Uniform(rng, -10, 10), Uniform(rng, -10, 10), Uniform(rng, -10, 10), q.coeffs();
  return v;
}

// |delta theta| < pi, where Minus(Plus(x, d), x) == d must hold.
Vector RandomSE2Delta(std::mt19937* rng) {
  return SE2Point(Uniform(rng, -2, 2), Uniform(rng, -2, 2), Uniform(rng, -3, 3));
}

Vector RandomSE3Delta(std::mt19937* rng) {
  Vector delta(6);
  for (int i = 0; i < 3; ++i) delta[i] = Uniform(rng, -2, 2);
  // Rotation part: Ceres' quaternion Plus rotates by 2|d|; Minus inverts it for |d| < pi/2.
  Eigen::Vector3d axis(Uniform(rng, -1, 1), Uniform(rng, -1, 1), Uniform(rng, -1, 1));
  axis = axis.normalized() * Uniform(rng, 0.0, 1.4);
  delta.tail<3>() = axis;
  return delta;
}

// The invariants at 200 random pairs of points x, y (drawn by `point`) with a delta each (drawn
// by `delta`, after the points), from the generator seeded with `seed`.
void ExpectInvariantsAtRandomPoints(const ceres::Manifold& manifold, unsigned seed,
                                    Vector (*point)(std::mt19937*),
                                    Vector (*delta)(std::mt19937*)) {
  std::mt19937 rng(seed);
  for (int trial = 0; trial < 200; ++trial) {
    SCOPED_TRACE("trial " + std::to_string(trial));
    const Vector x = point(&rng);
    const Vector y = point(&rng);
    ExpectInvariants(manifold, x, delta(&rng), y);
  }
}

TEST(SE2ManifoldTest, Sizes) {
  const SE2Manifold manifold;
  EXPECT_EQ(manifold.AmbientSize(), 3);
  EXPECT_EQ(manifold.TangentSize(), 3);
}

TEST(SE2ManifoldTest, InvariantsHoldAtRandomPoints) {
  ExpectInvariantsAtRandomPoints(SE2Manifold(), 42, RandomSE2Point, RandomSE2Delta);
}

TEST(SE2ManifoldTest, InvariantsHoldWithAnglesNearPlusMinusPi) {
  const SE2Manifold manifold;
  std::mt19937 rng(7);
  // The matchers' numeric Jacobians (Ridders, steps of 1e-4 and up) must not straddle the
  // wrap themselves, so the points stay >= 2e-3 away from +-pi; the deltas do cross it.
  const std::vector<double> angles = {M_PI - 2e-3,  M_PI - 1e-2, M_PI - 0.2,   -M_PI + 2e-3,
                                      -M_PI + 1e-2, -M_PI + 0.2, -M_PI + 5e-3, M_PI - 5e-3};
  const std::vector<double> delta_angles = {0.5, -0.5, 2e-3, -2e-3, 1.0, -1.0, 3.0, -3.0, 0.0};
  for (size_t i = 0; i < angles.size(); ++i) {
    for (double delta_angle : delta_angles) {
      SCOPED_TRACE("theta " + std::to_string(angles[i]) + " delta " + std::to_string(delta_angle));
      const Vector x = SE2Point(Uniform(&rng, -5, 5), Uniform(&rng, -5, 5), angles[i]);
      const Vector delta = SE2Point(Uniform(&rng, -1, 1), Uniform(&rng, -1, 1), delta_angle);
      // y on the other side of the wrap.
      const double other = angles[(i + 3) % angles.size()];
      const Vector y = SE2Point(Uniform(&rng, -5, 5), Uniform(&rng, -5, 5), other);
      ExpectInvariants(manifold, x, delta, y);
    }
  }
}

TEST(SE2ManifoldTest, PlusWrapsAcrossPi) {
  const SE2Manifold manifold;
  const double x[3] = {1.0, 2.0, M_PI - 0.1};
  const double delta[3] = {0.5, -0.5, 0.3};
  double result[3];
  ASSERT_TRUE(manifold.Plus(x, delta, result));
  EXPECT_DOUBLE_EQ(result[0], 1.5);
  EXPECT_DOUBLE_EQ(result[1], 1.5);
  EXPECT_NEAR(result[2], -M_PI + 0.2, 1e-12);
  EXPECT_GE(result[2], -M_PI);
  EXPECT_LT(result[2], M_PI);
}

TEST(SE2ManifoldTest, MinusTakesTheShortWayAcrossPi) {
  const SE2Manifold manifold;
  const double y[3] = {0.0, 0.0, -M_PI + 0.05};
  const double x[3] = {0.0, 0.0, M_PI - 0.05};
  double difference[3];
  ASSERT_TRUE(manifold.Minus(y, x, difference));
  EXPECT_NEAR(difference[2], 0.1, 1e-12);
  ASSERT_TRUE(manifold.Minus(x, y, difference));
  EXPECT_NEAR(difference[2], -0.1, 1e-12);
}

TEST(SE3ManifoldTest, Sizes) {
  const SE3Manifold manifold;
  EXPECT_EQ(manifold.AmbientSize(), 7);
  EXPECT_EQ(manifold.TangentSize(), 6);
}

TEST(SE3ManifoldTest, InvariantsHoldAtRandomPoints) {
  ExpectInvariantsAtRandomPoints(SE3Manifold(), 1234, RandomSE3Point, RandomSE3Delta);
}

TEST(SE3ManifoldTest, PlusKeepsQuaternionUnitAndTranslationEuclidean) {
  const SE3Manifold manifold;
  std::mt19937 rng(5);
  for (int trial = 0; trial < 50; ++trial) {
    const Vector x = RandomSE3Point(&rng);
    Vector delta(6);
    for (int i = 0; i < 6; ++i) delta[i] = Uniform(&rng, -0.7, 0.7);
    Vector result(7);
    ASSERT_TRUE(manifold.Plus(x.data(), delta.data(), result.data()));
    EXPECT_NEAR((result.head<3>() - x.head<3>() - delta.head<3>()).norm(), 0.0, 1e-12);
    EXPECT_NEAR(result.tail<4>().norm(), 1.0, 1e-12);
    // Ceres' convention: q (+) d = Exp(d) * q with a rotation by 2|d| about d.
    const Eigen::Vector3d d = delta.tail<3>();
    const Eigen::Quaterniond expected =
        Eigen::Quaterniond(Eigen::AngleAxisd(2.0 * d.norm(), d.normalized())) *
        Eigen::Quaterniond(x[6], x[3], x[4], x[5]);
    const Eigen::Quaterniond actual(result[6], result[3], result[4], result[5]);
    EXPECT_NEAR(actual.angularDistance(expected), 0.0, 1e-10);
  }
}

}  // namespace
}  // namespace cairn
