#include "cairn/factors/relative_pose_se2.h"

#include <cmath>

#include <ceres/sized_cost_function.h>

#include "cairn/core/information.h"
#include "cairn/core/vertex.h"
#include "factor_type_util.h"

namespace cairn {
namespace {

// g2o's SE2 error with hand-derived Jacobians: the same residual, computed in the same order, as
// the autodiff functor RelativePoseSE2Error (kept as the reference the tests compare against).
// With A = Xa^-1 * Xb (translation ab, from dx = tb - ta rotated by -theta_a) and e_t =
// R(z)^T (ab - z_t), e_theta = wrap(theta_b - theta_a - z_theta):
//   d ab / d ta = -R(a)^T, d ab / d theta_a = [ab_y, -ab_x], d ab / d tb = R(a)^T,
//   d e_theta / d theta_a = -1, d e_theta / d theta_b = 1 (the wrap is piecewise constant).
class RelativePoseSE2AnalyticCost final : public ceres::SizedCostFunction<3, 3, 3> {
 public:
  RelativePoseSE2AnalyticCost(const Eigen::Vector3d& measurement,
                              const Eigen::Matrix3d& sqrt_information)
      : measurement_(measurement),
        cz_(std::cos(measurement[2])),
        sz_(std::sin(measurement[2])),
        sqrt_information_(sqrt_information) {}

  bool Evaluate(double const* const* parameters, double* residuals,
                double** jacobians) const override {
    const double* a = parameters[0];
    const double* b = parameters[1];
    const double ca = std::cos(a[2]), sa = std::sin(a[2]);
    const double dx = b[0] - a[0], dy = b[1] - a[1];
    const double ab_x = ca * dx + sa * dy;
    const double ab_y = -sa * dx + ca * dy;
    const double ex = cz_ * (ab_x - measurement_[0]) + sz_ * (ab_y - measurement_[1]);
    const double ey = -sz_ * (ab_x - measurement_[0]) + cz_ * (ab_y - measurement_[1]);
    const double et = WrapAngle(b[2] - a[2] - measurement_[2]);
    for (int i = 0; i < 3; ++i) {
      residuals[i] = sqrt_information_(i, 0) * ex + sqrt_information_(i, 1) * ey +
                     sqrt_information_(i, 2) * et;
    }
    if (jacobians == nullptr) return true;
    // Rows of d ab / d [x y theta] of each block, then d e = blockdiag(R(z)^T, 1) d [ab, theta].
    const Eigen::Matrix2d rz_t = (Eigen::Matrix2d() << cz_, sz_, -sz_, cz_).finished();
    const Eigen::Matrix2d ra_t = (Eigen::Matrix2d() << ca, sa, -sa, ca).finished();
    for (int block = 0; block < 2; ++block) {
      if (jacobians[block] == nullptr) continue;
      Eigen::Matrix3d error_jacobian = Eigen::Matrix3d::Zero();
      if (block == 0) {
        error_jacobian.topLeftCorner<2, 2>() = -rz_t * ra_t;
        error_jacobian.block<2, 1>(0, 2) = rz_t * Eigen::Vector2d(ab_y, -ab_x);
        error_jacobian(2, 2) = -1.0;
      } else {
        error_jacobian.topLeftCorner<2, 2>() = rz_t * ra_t;
        error_jacobian(2, 2) = 1.0;
      }
      Eigen::Map<Eigen::Matrix<double, 3, 3, Eigen::RowMajor>> jacobian(jacobians[block]);
      jacobian.noalias() = sqrt_information_ * error_jacobian;
    }
    return true;
  }

 private:
  Eigen::Vector3d measurement_;
  double cz_, sz_;  // cos, sin of the measured angle
  Eigen::Matrix3d sqrt_information_;
};

}  // namespace

std::unique_ptr<ceres::CostFunction> MakeRelativePoseSE2Cost(const SE2& measurement,
                                                             const Eigen::Matrix3d& information) {
  const Eigen::Matrix3d sqrt_information = SquareRootInformation<3>(information);
  const Eigen::Vector3d z(measurement.t.x(), measurement.t.y(), measurement.theta);
  // Analytic Jacobians: cheaper than the autodiff functor (docs/benchmarks.md, "Analytic vs
  // autodiff Jacobians"); the hierarchy's many small solves evaluate every edge several times.
  return std::make_unique<RelativePoseSE2AnalyticCost>(z, sqrt_information);
}

FactorType RelativePoseSE2Type() {
  FactorType type =
      internal::RelativePoseShape<SE2>("relative_pose_se2", kRelativePoseSE2Tag, VertexKind::kSE2);
  type.make_cost = [](const Factor& factor) {
    return MakeRelativePoseSE2Cost(SE2::FromArray(factor.measurement.data()), factor.information);
  };
  return type;
}

}  // namespace cairn
