// Priors from weighted particle sets: on samples of known Gaussians (fixed seeds) the mean and
// the covariance come back within sampling error (tolerances 5 standard errors), in the
// factor's error coordinates (a mean heading near +-pi and rotated, correlated covariances make
// frame or wrap mistakes fail); importance weights are honoured; the heading mean is the
// intrinsic one; degenerate input gives a clear Status and leaves the factor untouched.
#include "cairn/factors/particle_prior.h"

#include <cmath>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <Eigen/LU>

#include "builtin_test_util.h"
#include "cairn/core/pose_graph.h"
#include "cairn/factors/pose_prior.h"
#include "cairn/factors/position_prior.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"

namespace cairn {
namespace {

using ::testing::HasSubstr;
using testing::RandomQuaternion;
using testing::Uniform;

constexpr int kSamples = 20000;

// n-dimensional zero-mean Gaussian samples with covariance `sigma`.
std::vector<Eigen::VectorXd> Gaussian(const Eigen::MatrixXd& sigma, int count, std::mt19937* rng) {
  const Eigen::MatrixXd l = sigma.llt().matrixL();
  std::normal_distribution<double> normal;
  std::vector<Eigen::VectorXd> samples(count);
  for (Eigen::VectorXd& sample : samples) {
    Eigen::VectorXd u(sigma.rows());
    for (int k = 0; k < u.size(); ++k) u[k] = normal(*rng);
    sample = l * u;
  }
  return samples;
}

// Each covariance entry within 5 standard errors, Var(C_ij) ~ (C_ii C_jj + C_ij^2) / n.
void ExpectCovarianceNear(const Eigen::MatrixXd& estimate, const Eigen::MatrixXd& truth, double n) {
  ASSERT_EQ(estimate.rows(), truth.rows());
  for (int i = 0; i < truth.rows(); ++i) {
    for (int j = 0; j < truth.cols(); ++j) {
      const double standard_error =
          std::sqrt((truth(i, i) * truth(j, j) + truth(i, j) * truth(i, j)) / n);
      EXPECT_NEAR(estimate(i, j), truth(i, j), 5 * standard_error) << "entry " << i << "," << j;
    }
  }
}

// Each component of the mean's error within 5 standard errors sqrt(C_ii / n).
void ExpectMeanErrorNear(const Eigen::VectorXd& error, const Eigen::MatrixXd& truth, double n) {
  for (int i = 0; i < error.size(); ++i) {
    EXPECT_NEAR(error[i], 0.0, 5 * std::sqrt(truth(i, i) / n)) << "component " << i;
  }
}

void ExpectInformationIsInverse(const Factor& prior, const ParticlePriorReport& report) {
  const int n = static_cast<int>(report.covariance.rows());
  EXPECT_LT((prior.information * report.covariance - Eigen::MatrixXd::Identity(n, n)).norm(), 1e-9);
}

TEST(ParticlePriorTest, SE2PoseRecoversAKnownGaussian) {
  Eigen::Matrix3d sigma;  // error coordinates: along, across the mean heading (m), heading (rad)
  sigma << 4.0, 0.6, 0.12, 0.6, 0.25, 0.0, 0.12, 0.0, 0.01;
  // A mean heading of 1.2 rad rotates the frame; one of pi - 0.05 makes headings wrap.
  for (const SE2& z : {SE2(10.0, -5.0, 1.2), SE2(-3.0, 7.0, M_PI - 0.05)}) {
    SCOPED_TRACE("mean heading " + std::to_string(z.theta));
    std::mt19937 rng(71);
    std::vector<WeightedPoseSE2> particles;
    int wrapped = 0;
    for (const Eigen::VectorXd& e : Gaussian(sigma, kSamples, &rng)) {
      const Eigen::Vector2d t = z.t + z.Rotation() * e.head<2>();
      particles.push_back({SE2(t.x(), t.y(), WrapAngle(z.theta + e[2])), 1.0});
      if (z.theta + e[2] >= M_PI) ++wrapped;
    }
    Factor prior;
    ParticlePriorReport report;
    const Status status = PosePriorSE2FromParticles(particles, 7, &prior, {}, &report);
    ASSERT_TRUE(status.ok()) << status.ToString();
    EXPECT_EQ(prior.tag, kPosePriorSE2Tag);
    EXPECT_EQ(prior.vertices, std::vector<VertexId>{7});
    EXPECT_EQ(report.used_particles, kSamples);
    EXPECT_NEAR(report.effective_sample_size, kSamples, 1e-6);
    ASSERT_EQ(prior.measurement.size(), 3u);
    const SE2 mean = SE2::FromArray(prior.measurement.data());
    Eigen::Vector3d mean_error;
    mean_error << z.Rotation().transpose() * (mean.t - z.t), WrapAngle(mean.theta - z.theta);
    ExpectMeanErrorNear(mean_error, sigma, kSamples);
    ExpectCovarianceNear(report.covariance, sigma, kSamples);
    ExpectInformationIsInverse(prior, report);
    if (z.theta > 3.0) {
      EXPECT_GT(wrapped, kSamples / 4);
    }
  }
}

TEST(ParticlePriorTest, SE3PoseRecoversAKnownGaussian) {
  std::mt19937 rng(72);
  Eigen::Matrix<double, 6, 6> sigma = testing::RandomInformation(6, &rng, 1.0);  // any SPD
  sigma.bottomRightCorner<3, 3>() *= 0.002;  // rotation errors (q.vec) of a few hundredths
  sigma.topRightCorner<3, 3>() *= 0.04;
  sigma.bottomLeftCorner<3, 3>() *= 0.04;
  ASSERT_GT(Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(sigma).eigenvalues().minCoeff(), 0.0);
  const SE3 z(Eigen::Vector3d(4, -2, 1), RandomQuaternion(&rng));
  std::vector<WeightedPoseSE3> particles;
  for (const Eigen::VectorXd& e : Gaussian(sigma, kSamples, &rng)) {
    ASSERT_LT(e.tail<3>().norm(), 1.0);
    const Eigen::Quaterniond dq(std::sqrt(1.0 - e.tail<3>().squaredNorm()), e[3], e[4], e[5]);
    SE3 x(z.t + z.q * Eigen::Vector3d(e.head<3>()), z.q * dq);
    if (Uniform(&rng, 0, 1) < 0.5) x.q.coeffs() *= -1.0;  // either sign
    particles.push_back({x, 1.0});
  }
  Factor prior;
  ParticlePriorReport report;
  const Status status = PosePriorSE3FromParticles(particles, 3, &prior, {}, &report);
  ASSERT_TRUE(status.ok()) << status.ToString();
  EXPECT_EQ(prior.tag, kPosePriorSE3Tag);
  ASSERT_EQ(prior.measurement.size(), 7u);
  const SE3 mean = SE3::FromArray(prior.measurement.data());
  EXPECT_NEAR(mean.q.norm(), 1.0, 1e-12);
  EXPECT_GE(mean.q.w(), 0.0);
  const Eigen::Quaterniond dq = z.q.conjugate() * mean.q;
  Eigen::Matrix<double, 6, 1> mean_error;
  mean_error << z.q.conjugate() * (mean.t - z.t), (dq.w() < 0 ? -1.0 : 1.0) * dq.vec();
  ExpectMeanErrorNear(mean_error, sigma, kSamples);
  ExpectCovarianceNear(report.covariance, sigma, kSamples);
  ExpectInformationIsInverse(prior, report);
}

TEST(ParticlePriorTest, PositionsRecoverKnownGaussians) {
  std::mt19937 rng(73);
  const Eigen::Matrix3d sigma3 = testing::RandomInformation(3, &rng, 2.0);
  const Eigen::Vector3d mu3(100, -50, 3);
  std::vector<WeightedPosition3> particles3;
  for (const Eigen::VectorXd& e : Gaussian(sigma3, kSamples, &rng))
    particles3.push_back({mu3 + e, 1.0});
  Factor prior3;
  ParticlePriorReport report3;
  ASSERT_TRUE(PositionPriorSE3FromParticles(particles3, 2, &prior3, {}, &report3).ok());
  EXPECT_EQ(prior3.tag, kPositionPriorSE3Tag);
  ExpectMeanErrorNear(Eigen::Vector3d(prior3.measurement.data()) - mu3, sigma3, kSamples);
  ExpectCovarianceNear(report3.covariance, sigma3, kSamples);
  ExpectInformationIsInverse(prior3, report3);

  // Importance weights: samples from a wider, shifted proposal weighted by target / proposal
  // densities. The unweighted mean would be ~0.5 sigma (about 70 standard errors) off.
  Eigen::Matrix2d sigma2;
  sigma2 << 2.0, -0.8, -0.8, 1.0;
  const Eigen::Vector2d mu2(-20, 30);
  const Eigen::Matrix2d proposal = 2.25 * sigma2;
  const Eigen::Vector2d shift =
      0.5 * Eigen::Vector2d(std::sqrt(sigma2(0, 0)), std::sqrt(sigma2(1, 1)));
  const Eigen::Matrix2d target_inverse = sigma2.inverse(), proposal_inverse = proposal.inverse();
  std::vector<WeightedPosition2> particles2;
  for (const Eigen::VectorXd& e : Gaussian(proposal, kSamples, &rng)) {
    const Eigen::Vector2d d = shift + e;  // offset from the target mean
    const double log_weight = -0.5 * d.dot(target_inverse * d) + 0.5 * e.dot(proposal_inverse * e);
    particles2.push_back({mu2 + d, std::exp(log_weight)});
  }
  Factor prior2;
  ParticlePriorReport report2;
  ASSERT_TRUE(PositionPriorSE2FromParticles(particles2, 2, &prior2, {}, &report2).ok());
  EXPECT_EQ(prior2.tag, kPositionPriorSE2Tag);
  EXPECT_LT(report2.effective_sample_size, 0.8 * kSamples);
  EXPECT_GT(report2.effective_sample_size, 0.2 * kSamples);
  ExpectMeanErrorNear(Eigen::Vector2d(prior2.measurement.data()) - mu2, sigma2,
                      report2.effective_sample_size);
  ExpectCovarianceNear(report2.covariance, sigma2, report2.effective_sample_size);
}

TEST(ParticlePriorTest, HeadingMeanIsTheIntrinsicMean) {
  // Headings 0, 0, 0, 2: the intrinsic mean (zero mean wrapped difference) is 0.5, the circular
  // mean atan2(sin 2, 3 + cos 2) ~0.34.
  const std::vector<WeightedPoseSE2> particles = {
      {SE2(0, 0, 0), 1}, {SE2(1, 0, 0), 1}, {SE2(0, 1, 0), 1}, {SE2(1, 1, 2), 1}};
  Factor prior;
  ASSERT_TRUE(PosePriorSE2FromParticles(particles, 0, &prior).ok());
  EXPECT_NEAR(prior.measurement[2], 0.5, 1e-12);
  // The same across the wrap.
  std::vector<WeightedPoseSE2> turned = particles;
  for (WeightedPoseSE2& p : turned) p.pose.theta = WrapAngle(p.pose.theta + M_PI - 0.2);
  ASSERT_TRUE(PosePriorSE2FromParticles(turned, 0, &prior).ok());
  EXPECT_NEAR(WrapAngle(prior.measurement[2] - (0.5 + M_PI - 0.2)), 0.0, 1e-12);
}

TEST(ParticlePriorTest, WeightsAreRelativeAndTheFactorIsUsable) {
  std::mt19937 rng(74);
  std::vector<WeightedPoseSE2> particles;
  for (int i = 0; i < 50; ++i) {
    particles.push_back(
        {SE2(Uniform(&rng, -1, 1), Uniform(&rng, -1, 1), Uniform(&rng, -0.2, 0.2)), 1.0});
  }
  Factor unit, huge, tiny;
  ASSERT_TRUE(PosePriorSE2FromParticles(particles, 0, &unit).ok());
  for (WeightedPoseSE2& p : particles) p.weight = 1e300;  // the sum would overflow
  ASSERT_TRUE(PosePriorSE2FromParticles(particles, 0, &huge).ok());
  for (WeightedPoseSE2& p : particles) p.weight = 1e-310;  // subnormal
  ASSERT_TRUE(PosePriorSE2FromParticles(particles, 0, &tiny).ok());
  EXPECT_EQ(huge.measurement, unit.measurement);
  EXPECT_EQ(huge.information, unit.information);
  EXPECT_EQ(tiny.information, unit.information);

  PoseGraph graph(&testing::BuiltinRegistry());
  ASSERT_TRUE(graph.AddVertex(0, VertexKind::kSE2, unit.measurement.data()).ok());
  ASSERT_TRUE(graph.AddFactor(unit).ok());
  EXPECT_LT(testing::CostChi2(graph), 1e-20);  // the vertex sits at the prior's mean
}

// Expects `status` to fail with `text` in its message and `prior` untouched.
void ExpectFails(const Status& status, const Factor& prior, const std::string& text) {
  EXPECT_FALSE(status.ok());
  EXPECT_THAT(status.message(), HasSubstr(text));
  EXPECT_EQ(prior.tag, "untouched");
}

TEST(ParticlePriorTest, DegenerateInputIsAClearStatus) {
  Factor prior;
  prior.tag = "untouched";
  std::mt19937 rng(75);
  auto spread2 = [&rng](int n) {
    std::vector<WeightedPosition2> p;
    for (int i = 0; i < n; ++i)
      p.push_back({Eigen::Vector2d(Uniform(&rng, -1, 1), Uniform(&rng, -1, 1)), 1.0});
    return p;
  };
  ExpectFails(PositionPriorSE2FromParticles({}, 0, &prior), prior, "total particle weight is zero");
  ExpectFails(PositionPriorSE2FromParticles(spread2(2), 0, &prior), prior,
              "2 particles with positive weight, a 2-dimensional covariance needs at least 3");
  std::vector<WeightedPosition2> zero_weights = spread2(10);
  for (WeightedPosition2& p : zero_weights) p.weight = 0.0;
  ExpectFails(PositionPriorSE2FromParticles(zero_weights, 0, &prior), prior,
              "total particle weight is zero");
  zero_weights[3].weight = zero_weights[5].weight = 2.0;  // zero-weight particles do not count
  ExpectFails(PositionPriorSE2FromParticles(zero_weights, 0, &prior), prior,
              "2 particles with positive weight");
  for (double bad :
       {-1.0, std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::infinity()}) {
    std::vector<WeightedPosition2> p = spread2(10);
    p[4].weight = bad;
    ExpectFails(PositionPriorSE2FromParticles(p, 0, &prior), prior, "particle 4: weight");
  }
  std::vector<WeightedPosition2> skewed = spread2(10);
  for (WeightedPosition2& p : skewed) p.weight = 1e-6;
  skewed[0].weight = 1.0;
  ExpectFails(PositionPriorSE2FromParticles(skewed, 0, &prior), prior, "effective sample size");
  std::vector<WeightedPosition2> not_finite = spread2(10);
  not_finite[1].position.y() = std::numeric_limits<double>::infinity();
  ExpectFails(PositionPriorSE2FromParticles(not_finite, 0, &prior), prior,
              "particle 1: not finite");
  std::vector<WeightedPosition2> on_a_line;
  for (int i = 0; i < 10; ++i) on_a_line.push_back({Eigen::Vector2d(i, 2.0 * i), 1.0});
  ExpectFails(PositionPriorSE2FromParticles(on_a_line, 0, &prior), prior,
              "singular or ill-conditioned");
  std::vector<WeightedPosition3> coincident(10, {Eigen::Vector3d(1, 2, 3), 1.0});
  ExpectFails(PositionPriorSE3FromParticles(coincident, 0, &prior), prior,
              "singular or ill-conditioned");

  // Poses: one heading for all, headings spread evenly, rotations without a unique mean.
  std::vector<WeightedPoseSE2> same_heading;
  for (const WeightedPosition2& p : spread2(10))
    same_heading.push_back({SE2(p.position.x(), p.position.y(), 0.4), 1.0});
  ExpectFails(PosePriorSE2FromParticles(same_heading, 0, &prior), prior,
              "singular or ill-conditioned");
  std::vector<WeightedPoseSE2> around;
  for (int k = 0; k < 8; ++k)
    around.push_back({SE2(Uniform(&rng, -1, 1), Uniform(&rng, -1, 1), k * M_PI / 4), 1.0});
  ExpectFails(PosePriorSE2FromParticles(around, 0, &prior), prior, "headings have no mean");
  std::vector<WeightedPoseSE3> spun;
  for (int k = 0; k < 8; ++k) {
    const Eigen::Quaterniond q(Eigen::AngleAxisd(k * M_PI / 4, Eigen::Vector3d::UnitZ()));
    spun.push_back(
        {SE3(Eigen::Vector3d(Uniform(&rng, -1, 1), Uniform(&rng, -1, 1), Uniform(&rng, -1, 1)), q),
         1.0});
  }
  ExpectFails(PosePriorSE3FromParticles(spun, 0, &prior), prior, "rotations have no unique mean");
  std::vector<WeightedPoseSE3> zero_q(10);
  zero_q[6].pose.q.coeffs().setZero();
  ExpectFails(PosePriorSE3FromParticles(zero_q, 0, &prior), prior,
              "particle 6: quaternion is zero");

  ParticlePriorOptions options;
  options.min_eigenvalue_ratio = 0.0;
  ExpectFails(PositionPriorSE2FromParticles(spread2(10), 0, &prior, options), prior,
              "min_eigenvalue_ratio");
  // A strict ratio rejects an anisotropic but regular set that the default accepts.
  std::vector<WeightedPosition2> thin = spread2(100);
  for (WeightedPosition2& p : thin) p.position.y() *= 1e-3;
  Factor accepted;
  EXPECT_TRUE(PositionPriorSE2FromParticles(thin, 0, &accepted).ok());
  options.min_eigenvalue_ratio = 1e-4;
  ExpectFails(PositionPriorSE2FromParticles(thin, 0, &prior, options), prior, "ill-conditioned");
}

}  // namespace
}  // namespace cairn
