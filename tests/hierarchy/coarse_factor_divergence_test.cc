// CoarseFactorDivergence (hierarchy/src/coarse_factor_divergence.h) against the closed form of
// the Kullback-Leibler divergence of two Gaussians, on planar and 3D relative poses and priors.
#include "coarse_factor_divergence.h"

#include <cmath>
#include <limits>

#include "cairn/factors/pose_prior.h"
#include "cairn/factors/relative_pose_se3.h"
#include "hierarchy/hierarchy_test_util.h"

namespace cairn::testing {
namespace {

using internal::CoarseFactorDivergence;

double Divergence(const Factor& current, const Factor& replacement) {
  double divergence = -1.0;
  const Status status =
      CoarseFactorDivergence(BuiltinRegistry(), current, replacement, &divergence);
  EXPECT_TRUE(status.ok()) << status.ToString();
  return divergence;
}

Factor Se3Edge(VertexId a, VertexId b, const Eigen::Vector3d& t, double angle_z, double info) {
  Factor factor;
  factor.tag = kRelativePoseSE3Tag;
  factor.vertices = {a, b};
  const Eigen::Quaterniond q(Eigen::AngleAxisd(angle_z, Eigen::Vector3d::UnitZ()));
  factor.measurement = {t.x(), t.y(), t.z(), q.x(), q.y(), q.z(), q.w()};
  factor.information = info * Eigen::MatrixXd::Identity(6, 6);
  return factor;
}

TEST(CoarseFactorDivergence, IsZeroForEqualFactors) {
  const Factor planar = Se2Edge(3, 7, 1.0, -0.5, 0.7, 40.0, 300.0);
  EXPECT_NEAR(Divergence(planar, planar), 0.0, 1e-12);
  const Factor spatial = Se3Edge(1, 2, {0.4, 2.0, -1.0}, 1.2, 25.0);
  EXPECT_NEAR(Divergence(spatial, spatial), 0.0, 1e-12);
}

TEST(CoarseFactorDivergence, MeanShiftIsHalfTheWhitenedSquare) {
  // A 0.3 m shift along the measurement's x with translation information 100: 0.5 * 100 * 0.09.
  const Factor current = Se2Edge(0, 1, 1.0, 0.0, 0.0);
  const Factor shifted = Se2Edge(0, 1, 1.3, 0.0, 0.0);
  EXPECT_NEAR(Divergence(current, shifted), 0.5 * 100.0 * 0.09, 1e-9);
  // The same in 3D, along z (SE3 error: translation in the measurement's frame).
  const Factor current3 = Se3Edge(0, 1, {1.0, 0.0, 0.0}, 0.0, 50.0);
  const Factor shifted3 = Se3Edge(0, 1, {1.0, 0.0, 0.2}, 0.0, 50.0);
  EXPECT_NEAR(Divergence(current3, shifted3), 0.5 * 50.0 * 0.04, 1e-9);
  // A prior moved by (0.1, -0.2): 0.5 * 100 * 0.05.
  Factor prior;
  prior.tag = kPosePriorSE2Tag;
  prior.vertices = {4};
  prior.measurement = {2.0, 1.0, 0.3};
  prior.information = Eigen::Vector3d(100.0, 100.0, 100.0).asDiagonal();
  Factor moved = prior;
  moved.measurement = {2.1, 0.8, 0.3};
  EXPECT_NEAR(Divergence(prior, moved), 0.5 * 100.0 * 0.05, 1e-9);
}

TEST(CoarseFactorDivergence, InformationChangeIsTheGaussiansTerm) {
  // Same mean, information scaled by s: 0.5 * d * (s - 1 - ln s), d = 3 in the plane, 6 in space.
  for (double s : {0.25, 2.0, 4.0}) {
    const Factor current = Se2Edge(0, 1, 1.0, 0.5, 0.1, 100.0, 100.0);
    const Factor scaled = Se2Edge(0, 1, 1.0, 0.5, 0.1, 100.0 * s, 100.0 * s);
    EXPECT_NEAR(Divergence(current, scaled), 1.5 * (s - 1.0 - std::log(s)), 1e-9) << s;
    const Factor current3 = Se3Edge(0, 1, {1.0, 2.0, 0.0}, 0.4, 10.0);
    const Factor scaled3 = Se3Edge(0, 1, {1.0, 2.0, 0.0}, 0.4, 10.0 * s);
    EXPECT_NEAR(Divergence(current3, scaled3), 3.0 * (s - 1.0 - std::log(s)), 1e-9) << s;
  }
}

TEST(CoarseFactorDivergence, MeanAndInformationChangeTogetherWhitenWithTheReplacement) {
  // 0.3 m along x, information 100 -> 400 (all axes): 0.5 (400 * 0.09 + 3 (4 - 1 - ln 4)).
  const Factor current = Se2Edge(0, 1, 1.0, 0.0, 0.0, 100.0, 100.0);
  const Factor replacement = Se2Edge(0, 1, 1.3, 0.0, 0.0, 400.0, 400.0);
  EXPECT_NEAR(Divergence(current, replacement), 0.5 * (36.0 + 3.0 * (3.0 - std::log(4.0))), 1e-9);
  // Its reverse whitens with the other information: 0.5 (100 * 0.09 + 3 (1/4 - 1 + ln 4)).
  EXPECT_NEAR(Divergence(replacement, current), 0.5 * (9.0 + 3.0 * (0.25 - 1.0 + std::log(4.0))),
              1e-9);
}

TEST(CoarseFactorDivergence, SpatialRotationsAndPriorsInTheFactorsErrorCoordinates) {
  // A yaw of 0.2 rad between the measurements: the SE3 error's rotation part is the quaternion's
  // vector part, sin(0.1) about z, so 0.5 * 50 * sin(0.1)^2.
  const Factor current = Se3Edge(0, 1, {1.0, 2.0, 0.5}, 0.3, 50.0);
  const Factor turned = Se3Edge(0, 1, {1.0, 2.0, 0.5}, 0.5, 50.0);
  EXPECT_NEAR(Divergence(current, turned), 0.5 * 50.0 * std::pow(std::sin(0.1), 2), 1e-9);
  // An SE3 prior moved by (0.1, 0, -0.2) at information 20: 0.5 * 20 * 0.05.
  Factor prior;
  prior.tag = kPosePriorSE3Tag;
  prior.vertices = {2};
  prior.measurement = {1.0, 1.0, 1.0, 0.0, 0.0, 0.0, 1.0};
  prior.information = 20.0 * Eigen::MatrixXd::Identity(6, 6);
  Factor moved = prior;
  moved.measurement = {1.1, 1.0, 0.8, 0.0, 0.0, 0.0, 1.0};
  EXPECT_NEAR(Divergence(prior, moved), 0.5 * 20.0 * 0.05, 1e-9);
}

TEST(CoarseFactorDivergence, DifferentFactorsAreInfinitelyFarAndBadInputIsAStatus) {
  const Factor current = Se2Edge(0, 1, 1.0, 0.0, 0.0);
  Factor other_vertices = Se2Edge(0, 2, 1.0, 0.0, 0.0);
  EXPECT_EQ(Divergence(current, other_vertices), std::numeric_limits<double>::infinity());
  Factor robust = current;
  robust.robust.type = RobustKernel::Type::kDcs;
  EXPECT_EQ(Divergence(current, robust), std::numeric_limits<double>::infinity());
  Factor wider = robust;
  wider.robust.width = 3.0;
  EXPECT_EQ(Divergence(robust, wider), std::numeric_limits<double>::infinity());

  double divergence = 0.0;
  EXPECT_FALSE(CoarseFactorDivergence(BuiltinRegistry(), current, current, nullptr).ok());
  Factor unknown = current;
  unknown.tag = "EDGE_SE2_XY";
  EXPECT_EQ(CoarseFactorDivergence(BuiltinRegistry(), unknown, unknown, &divergence).code(),
            Status::Code::kInvalidArgument);
  Factor singular = current;
  singular.information(2, 2) = 0.0;
  EXPECT_EQ(CoarseFactorDivergence(BuiltinRegistry(), singular, current, &divergence).code(),
            Status::Code::kInvalidArgument);
  Factor short_measurement = current;
  short_measurement.measurement.pop_back();
  EXPECT_EQ(
      CoarseFactorDivergence(BuiltinRegistry(), short_measurement, current, &divergence).code(),
      Status::Code::kInvalidArgument);
  // The replacement is checked too (its measurement and information sizes).
  EXPECT_EQ(
      CoarseFactorDivergence(BuiltinRegistry(), current, short_measurement, &divergence).code(),
      Status::Code::kInvalidArgument);
  Factor wide_information = current;
  wide_information.information = Eigen::MatrixXd::Identity(6, 6);
  EXPECT_EQ(
      CoarseFactorDivergence(BuiltinRegistry(), current, wide_information, &divergence).code(),
      Status::Code::kInvalidArgument);
  // A tag's vertex count: a relative pose on one vertex, a prior on two.
  Factor one_vertex = current;
  one_vertex.vertices = {0};
  EXPECT_EQ(CoarseFactorDivergence(BuiltinRegistry(), one_vertex, one_vertex, &divergence).code(),
            Status::Code::kInvalidArgument);
  Factor prior;
  prior.tag = kPosePriorSE2Tag;
  prior.vertices = {4, 5};
  prior.measurement = {2.0, 1.0, 0.3};
  prior.information = Eigen::Matrix3d::Identity();
  EXPECT_EQ(CoarseFactorDivergence(BuiltinRegistry(), prior, prior, &divergence).code(),
            Status::Code::kInvalidArgument);
  // A non-finite replacement measurement does not evaluate.
  Factor not_a_number = current;
  not_a_number.measurement[0] = std::nan("");
  EXPECT_FALSE(CoarseFactorDivergence(BuiltinRegistry(), current, not_a_number, &divergence).ok());
}

}  // namespace
}  // namespace cairn::testing
