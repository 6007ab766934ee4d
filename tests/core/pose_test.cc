// SE2 / SE3 pose types and WrapAngle: group identities, agreement with Eigen isometries,
// array layouts.
#include "cairn/core/pose.h"

#include <cmath>
#include <limits>
#include <random>
#include <vector>

#include "gtest/gtest.h"
#include "test_util.h"

namespace cairn {
namespace {

using testing::RandomQuaternion;
using testing::Uniform;

SE2 RandomSE2(std::mt19937* rng) {
  return SE2(Uniform(rng, -10, 10), Uniform(rng, -10, 10), Uniform(rng, -M_PI, M_PI));
}

SE3 RandomSE3(std::mt19937* rng) {
  return SE3(Eigen::Vector3d(Uniform(rng, -10, 10), Uniform(rng, -10, 10), Uniform(rng, -10, 10)),
             RandomQuaternion(rng));
}

void ExpectPoseNear(const SE2& actual, const SE2& expected, double tolerance) {
  EXPECT_NEAR(actual.t.x(), expected.t.x(), tolerance);
  EXPECT_NEAR(actual.t.y(), expected.t.y(), tolerance);
  EXPECT_NEAR(WrapAngle(actual.theta - expected.theta), 0.0, tolerance);
}

void ExpectPoseNear(const SE3& actual, const SE3& expected, double tolerance) {
  EXPECT_NEAR((actual.t - expected.t).norm(), 0.0, tolerance);
  EXPECT_NEAR(actual.q.angularDistance(expected.q), 0.0, tolerance);
}

// Group identities that SE2 and SE3 both satisfy at a, b and c, to 1e-12.
template <typename Pose>
void ExpectGroupIdentities(const Pose& a, const Pose& b, const Pose& c) {
  ExpectPoseNear(a * a.Inverse(), Pose(), 1e-12);
  ExpectPoseNear(a.Inverse() * a, Pose(), 1e-12);
  ExpectPoseNear(a.Between(a * b), b, 1e-12);
  ExpectPoseNear((a * b) * c, a * (b * c), 1e-12);
  ExpectPoseNear((a * b).Inverse(), b.Inverse() * a.Inverse(), 1e-12);
}

// The Eigen isometry of `pose` through its array (ToArray, then testing::Isometry2 / Isometry3):
// independent of cairn's own composition.
Eigen::Isometry2d IsometryOf(const SE2& pose) {
  double x[3];
  pose.ToArray(x);
  return testing::Isometry2(x);
}

Eigen::Isometry3d IsometryOf(const SE3& pose) {
  double x[7];
  pose.ToArray(x);
  return testing::Isometry3(x);
}

// a * b is the product of their Eigen isometries, to 1e-12.
template <typename Pose>
void ExpectComposeMatchesIsometry(const Pose& a, const Pose& b) {
  const auto expected = IsometryOf(a) * IsometryOf(b);
  EXPECT_NEAR((expected.matrix() - IsometryOf(a * b).matrix()).norm(), 0.0, 1e-12);
}

TEST(WrapAngleTest, ResultIsCongruentAndInRange) {
  std::mt19937 rng(3);
  std::vector<double> angles = {0.0,      M_PI,      -M_PI,    2 * M_PI,  -2 * M_PI,
                                3 * M_PI, -3 * M_PI, M_PI / 2, -M_PI / 2, 1e3,
                                -1e3,     7.5,       -7.5};
  for (int i = 0; i < 1000; ++i) angles.push_back(Uniform(&rng, -50, 50));
  for (double angle : angles) {
    const double wrapped = WrapAngle(angle);
    EXPECT_GE(wrapped, -M_PI) << angle;
    EXPECT_LT(wrapped, M_PI) << angle;
    EXPECT_NEAR(std::cos(wrapped), std::cos(angle), 1e-12) << angle;
    EXPECT_NEAR(std::sin(wrapped), std::sin(angle), 1e-12) << angle;
  }
  EXPECT_DOUBLE_EQ(WrapAngle(M_PI), -M_PI);  // [-pi, pi): pi maps to -pi
  EXPECT_DOUBLE_EQ(WrapAngle(-M_PI), -M_PI);
  EXPECT_NEAR(WrapAngle(M_PI + 0.25), -M_PI + 0.25, 1e-12);
  EXPECT_NEAR(WrapAngle(-M_PI - 0.25), M_PI - 0.25, 1e-12);
  EXPECT_NEAR(WrapAngle(4 * M_PI + 1.0), 1.0, 1e-12);
}

// The documented range is [-pi, pi). Just below -pi (and just below -3pi, ...) the fmod result
// plus 2*pi rounds up to 2*pi, so WrapAngle returns +pi.
TEST(WrapAngleTest, NeverReturnsPiForAnglesJustBelowMinusPi) {
  const double inf = std::numeric_limits<double>::infinity();
  for (double angle : {std::nextafter(-M_PI, -inf), std::nextafter(-3 * M_PI, -inf),
                       std::nextafter(std::nextafter(-M_PI, -inf), -inf)}) {
    const double wrapped = WrapAngle(angle);
    EXPECT_LT(wrapped, M_PI) << "WrapAngle(" << angle << ") = " << wrapped;
    EXPECT_GE(wrapped, -M_PI) << "WrapAngle(" << angle << ") = " << wrapped;
  }
}

// An angle already in [-pi, pi) should come back unchanged; WrapAngle computes
// (angle + pi) - pi, which rounds it to a multiple of ulp(pi) ~ 4.4e-16 (tiny angles lose all
// relative precision, e.g. 1e-10 -> 1.0000000827e-10, 1e-17 -> 0).
TEST(WrapAngleTest, KeepsAnglesInRangeExactly) {
  for (double angle : {0.1, -2.5, 1e-10, 1e-17, -3e-12, 3.0}) {
    EXPECT_EQ(WrapAngle(angle), angle) << "angle " << angle;
  }
}

TEST(SE2Test, ArrayLayoutAndRotation) {
  const double xyt[3] = {1.0, -2.0, 0.3};
  const SE2 pose = SE2::FromArray(xyt);
  double out[3];
  pose.ToArray(out);
  EXPECT_EQ(out[0], 1.0);
  EXPECT_EQ(out[1], -2.0);
  EXPECT_EQ(out[2], 0.3);
  const Eigen::Matrix2d r = pose.Rotation();
  EXPECT_NEAR(r(0, 0), std::cos(0.3), 1e-15);
  EXPECT_NEAR(r(1, 0), std::sin(0.3), 1e-15);
  EXPECT_NEAR((r.transpose() * r - Eigen::Matrix2d::Identity()).norm(), 0.0, 1e-15);
}

TEST(SE2Test, GroupIdentities) {
  std::mt19937 rng(11);
  for (int trial = 0; trial < 200; ++trial) {
    const SE2 a = RandomSE2(&rng), b = RandomSE2(&rng), c = RandomSE2(&rng);
    ExpectGroupIdentities(a, b, c);
    ExpectPoseNear(a.Between(b), a.Inverse() * b, 1e-15);
    ExpectPoseNear(a.Inverse().Inverse(), a, 1e-12);
    const double composed = (a * b).theta;
    EXPECT_GE(composed, -M_PI);
    EXPECT_LT(composed, M_PI);
  }
}

TEST(SE2Test, ComposeMatchesEigenIsometry) {
  std::mt19937 rng(12);
  for (int trial = 0; trial < 100; ++trial) {
    const SE2 a = RandomSE2(&rng), b = RandomSE2(&rng);
    ExpectComposeMatchesIsometry(a, b);
    // A point in b's frame, mapped through a * b.
    const Eigen::Vector2d p(Uniform(&rng, -3, 3), Uniform(&rng, -3, 3));
    const Eigen::Vector2d expected = IsometryOf(a) * IsometryOf(b) * p;
    EXPECT_NEAR(((a * b).Rotation() * p + (a * b).t - expected).norm(), 0.0, 1e-12);
  }
}

TEST(SE3Test, ArrayLayoutIsXyzThenEigenCoeffs) {
  const double xyzq[7] = {1, 2, 3, 0.5, -0.5, 0.5, 0.5};
  const SE3 pose = SE3::FromArray(xyzq);
  EXPECT_EQ(pose.t, Eigen::Vector3d(1, 2, 3));
  EXPECT_EQ(pose.q.x(), 0.5);
  EXPECT_EQ(pose.q.y(), -0.5);
  EXPECT_EQ(pose.q.z(), 0.5);
  EXPECT_EQ(pose.q.w(), 0.5);
  double out[7];
  pose.ToArray(out);
  for (int i = 0; i < 7; ++i) EXPECT_EQ(out[i], xyzq[i]) << i;
}

TEST(SE3Test, GroupIdentities) {
  std::mt19937 rng(21);
  for (int trial = 0; trial < 200; ++trial) {
    const SE3 a = RandomSE3(&rng), b = RandomSE3(&rng), c = RandomSE3(&rng);
    ExpectGroupIdentities(a, b, c);
    EXPECT_NEAR((a * b).q.norm(), 1.0, 1e-15);
  }
}

TEST(SE3Test, ComposeMatchesEigenIsometry) {
  std::mt19937 rng(22);
  for (int trial = 0; trial < 100; ++trial) {
    const SE3 a = RandomSE3(&rng), b = RandomSE3(&rng);
    ExpectComposeMatchesIsometry(a, b);
    EXPECT_NEAR((IsometryOf(a).inverse().matrix() - IsometryOf(a.Inverse()).matrix()).norm(), 0.0,
                1e-12);
  }
}

}  // namespace
}  // namespace cairn
