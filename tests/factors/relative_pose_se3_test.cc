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

#include <Eigen/Cholesky>
#include <ceres/autodiff_cost_function.h>
#include <ceres/gradient_checker.h>

#include "cairn/core/factor.h"
#include "cairn/core/manifolds.h"
#include "cairn/core/pose.h"
#include "cairn/factors/relative_pose_se3_error.h"
#include "gtest/gtest.h"
#include "test_util.h"

namespace cairn {
namespace {

using testing::RandomQuaternion;
using testing::Uniform;
using Matrix6d = Eigen::Matrix<double, 6, 6>;
using Vector6d = Eigen::Matrix<double, 6, 1>;

struct State {
  double a[7], b[7], z[7];
  Matrix6d information;
};

Eigen::Vector3d RandomVector(std::mt19937* rng, double half_width) {
  return Eigen::Vector3d(Uniform(rng, -half_width, half_width), Uniform(rng, -half_width, half_width),
                         Uniform(rng, -half_width, half_width));
}

// Xb = Xa * Z * E with an error rotation of up to ~2.6 rad (|w| of the error stays >= 0.26,
// away from the sign flip), and random quaternion signs for a, b and z.
State RandomState(std::mt19937* rng) {
  State s;
  const SE3 xa(RandomVector(rng, 20), RandomQuaternion(rng));
  const SE3 z(RandomVector(rng, 3), RandomQuaternion(rng));
  const Eigen::Vector3d axis = RandomVector(rng, 1).normalized();
  const SE3 e(RandomVector(rng, 0.5), Eigen::Quaterniond(Eigen::AngleAxisd(Uniform(rng, 0, 2.6), axis)));
  const SE3 xb = xa * z * e;
  xa.ToArray(s.a);
  xb.ToArray(s.b);
  z.ToArray(s.z);
  for (double* q : {s.a + 3, s.b + 3, s.z + 3}) {
    if (Uniform(rng, 0, 1) < 0.5) {
      for (int k = 0; k < 4; ++k) q[k] = -q[k];
    }
  }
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

Vector6d Residual(const ceres::CostFunction& cost, const State& s) {
  const double* parameters[2] = {s.a, s.b};
  Vector6d residual;
  EXPECT_TRUE(cost.Evaluate(parameters, residual.data(), nullptr));
  return residual;
}

void ExpectMatchesG2o(const ceres::CostFunction& cost, const State& s) {
  ASSERT_EQ(cost.num_residuals(), 6);
  ASSERT_EQ(cost.parameter_block_sizes(), (std::vector<int32_t>{7, 7}));
  const Vector6d e = testing::G2oErrorSE3(s.a, s.b, s.z);
  const Matrix6d u = s.information.llt().matrixU();
  const Vector6d r = Residual(cost, s);
  EXPECT_NEAR((r - u * e).norm(), 0.0, 1e-10 * (1.0 + e.norm()))
      << "r   " << r.transpose() << "\nU e " << (u * e).transpose();
  EXPECT_NEAR(r.squaredNorm(), e.dot(s.information * e), 1e-9 * (1.0 + e.dot(s.information * e)));
}

void ExpectJacobiansMatchNumeric(const ceres::CostFunction& cost, const State& s) {
  const SE3Manifold manifold;
  const std::vector<const ceres::Manifold*> manifolds = {&manifold, &manifold};
  const ceres::GradientChecker checker(&cost, &manifolds, ceres::NumericDiffOptions());
  const double* parameters[2] = {s.a, s.b};
  // ProbeResults is only filled (and destroyed here) on failure: its Eigen matrices are
  // allocated inside libceres, and under CAIRN_SANITIZE (ASan) Eigen sets
  // EIGEN_MALLOC_ALREADY_ALIGNED=0 in this instrumented code but not in the system libceres,
  // so freeing them here would be a heap-buffer-overflow.
  if (checker.Probe(parameters, 1e-7, nullptr)) return;
  ceres::GradientChecker::ProbeResults results;
  checker.Probe(parameters, 1e-7, &results);
  ADD_FAILURE() << results.error_log;
}

TEST(RelativePoseSE3Test, ResidualsAndJacobiansAtRandomStates) {
  std::mt19937 rng(31337);
  int negative_w = 0;
  for (int trial = 0; trial < 60; ++trial) {
    SCOPED_TRACE("trial " + std::to_string(trial));
    const State s = RandomState(&rng);
    if (RawErrorW(s) < 0) ++negative_w;
    const std::unique_ptr<ceres::CostFunction> cost =
        MakeRelativePoseSE3Cost(SE3::FromArray(s.z), s.information);
    ExpectMatchesG2o(*cost, s);
    ExpectJacobiansMatchNumeric(*cost, s);
  }
  EXPECT_GE(negative_w, 15);  // the w < 0 branch was exercised
}

TEST(RelativePoseSE3Test, RegistryPathGivesTheSameCost) {
  const FactorType* type = testing::BuiltinRegistry().Find(kRelativePoseSE3Tag);
  ASSERT_NE(type, nullptr);
  std::mt19937 rng(99);
  for (int trial = 0; trial < 50; ++trial) {
    SCOPED_TRACE("trial " + std::to_string(trial));
    const State s = RandomState(&rng);
    Factor factor;
    factor.tag = kRelativePoseSE3Tag;
    factor.vertices = {0, 1};
    factor.measurement.assign(s.z, s.z + 7);
    factor.information = s.information;
    const std::unique_ptr<ceres::CostFunction> cost = type->make_cost(factor);
    ASSERT_NE(cost, nullptr);
    ExpectMatchesG2o(*cost, s);
    ExpectJacobiansMatchNumeric(*cost, s);
    const std::unique_ptr<ceres::CostFunction> direct =
        MakeRelativePoseSE3Cost(SE3::FromArray(s.z), s.information);
    EXPECT_EQ(Residual(*cost, s), Residual(*direct, s));
  }
}

TEST(RelativePoseSE3Test, ResidualDoesNotDependOnQuaternionSigns) {
  std::mt19937 rng(4);
  for (int trial = 0; trial < 30; ++trial) {
    State s = RandomState(&rng);
    const std::unique_ptr<ceres::CostFunction> cost =
        MakeRelativePoseSE3Cost(SE3::FromArray(s.z), s.information);
    const Vector6d r = Residual(*cost, s);
    for (double* q : {s.a + 3, s.b + 3}) {
      for (int k = 0; k < 4; ++k) q[k] = -q[k];
      EXPECT_NEAR((Residual(*cost, s) - r).norm(), 0.0, 1e-12);
    }
    SE3 flipped = SE3::FromArray(s.z);
    flipped.q.coeffs() *= -1.0;
    EXPECT_NEAR((Residual(*MakeRelativePoseSE3Cost(flipped, s.information), s) - r).norm(), 0.0, 1e-12);
  }
}

TEST(RelativePoseSE3Test, NonUnitMeasurementQuaternionIsNormalized) {
  std::mt19937 rng(6);
  const State s = RandomState(&rng);
  SE3 scaled = SE3::FromArray(s.z);
  scaled.q.coeffs() *= 3.5;
  const Vector6d expected = Residual(*MakeRelativePoseSE3Cost(SE3::FromArray(s.z), s.information), s);
  EXPECT_NEAR((Residual(*MakeRelativePoseSE3Cost(scaled, s.information), s) - expected).norm(), 0.0, 1e-12);
}

TEST(RelativePoseSE3Test, ZeroAtTheMeasurement) {
  std::mt19937 rng(8);
  const SE3 a(RandomVector(&rng, 5), RandomQuaternion(&rng));
  const SE3 z(RandomVector(&rng, 2), RandomQuaternion(&rng));
  double xa[7], xb[7];
  a.ToArray(xa);
  (a * z).ToArray(xb);
  const std::unique_ptr<ceres::CostFunction> cost =
      MakeRelativePoseSE3Cost(z, testing::RandomInformation(6, &rng, 10.0));
  const double* parameters[2] = {xa, xb};
  double residual[6];
  ASSERT_TRUE(cost->Evaluate(parameters, residual, nullptr));
  for (double r : residual) EXPECT_NEAR(r, 0.0, 1e-12);
}

}  // namespace
}  // namespace cairn

namespace cairn {
namespace {

// The built-in cost has hand-derived Jacobians; the autodiff functor of the same error is the
// reference. They must agree on residuals and on Jacobians in the manifold's tangent space.
TEST(RelativePoseSE3Test, AnalyticCostMatchesTheAutodiffFunctor) {
  std::mt19937 rng(2024);
  const SE3Manifold manifold;
  for (int trial = 0; trial < 50; ++trial) {
    const State s = RandomState(&rng);
    const SE3 z = SE3::FromArray(s.z);
    const Matrix6d sqrt_information = s.information.llt().matrixU();
    const std::unique_ptr<ceres::CostFunction> analytic = MakeRelativePoseSE3Cost(z, s.information);
    const ceres::AutoDiffCostFunction<RelativePoseSE3Error, 6, 7, 7> autodiff(
        new RelativePoseSE3Error(z.t, z.q.normalized(), sqrt_information));
    const double* parameters[2] = {s.a, s.b};
    Vector6d residual[2];
    Eigen::Matrix<double, 6, 7, Eigen::RowMajor> ambient[2][2];
    double* jacobians[2][2] = {{ambient[0][0].data(), ambient[0][1].data()},
                               {ambient[1][0].data(), ambient[1][1].data()}};
    ASSERT_TRUE(analytic->Evaluate(parameters, residual[0].data(), jacobians[0]));
    ASSERT_TRUE(autodiff.Evaluate(parameters, residual[1].data(), jacobians[1]));
    EXPECT_LT((residual[0] - residual[1]).cwiseAbs().maxCoeff(), 1e-9 * (1 + residual[1].norm()));
    for (int block = 0; block < 2; ++block) {
      Eigen::Matrix<double, 7, 6, Eigen::RowMajor> plus;
      ASSERT_TRUE(manifold.PlusJacobian(parameters[block], plus.data()));
      const Eigen::Matrix<double, 6, 6> expected = ambient[1][block] * plus;
      const Eigen::Matrix<double, 6, 6> actual = ambient[0][block] * plus;
      EXPECT_LT((actual - expected).cwiseAbs().maxCoeff(), 1e-8 * (1 + expected.cwiseAbs().maxCoeff()))
          << "trial " << trial << " block " << block;
    }
  }
}

}  // namespace
}  // namespace cairn
