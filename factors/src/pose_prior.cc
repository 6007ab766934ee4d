#include "cairn/factors/pose_prior.h"

#include <ceres/sized_cost_function.h>
#include <Eigen/Geometry>

#include "cairn/core/information.h"
#include "factor_type_util.h"

namespace cairn {
namespace {

// EDGE_PRIOR_SE2: e = [R(theta_z)^T (t - t_z), wrap(theta - theta_z)]. The Jacobian with respect
// to [x y theta] is constant: blockdiag(R(theta_z)^T, 1) (the wrap's shift is piecewise constant).
class PosePriorSE2Cost final : public ceres::SizedCostFunction<3, 3> {
 public:
  PosePriorSE2Cost(const SE2& measurement, const Eigen::Matrix3d& sqrt_information)
      : measurement_(measurement), sqrt_information_(sqrt_information) {
    Eigen::Matrix3d de = Eigen::Matrix3d::Identity();
    de.topLeftCorner<2, 2>() = measurement.Rotation().transpose();
    jacobian_ = sqrt_information_ * de;
  }

  bool Evaluate(double const* const* parameters, double* residuals,
                double** jacobians) const override {
    const double* x = parameters[0];
    const Eigen::Vector2d dt = Eigen::Vector2d(x[0], x[1]) - measurement_.t;
    Eigen::Vector3d error;
    error.head<2>() = measurement_.Rotation().transpose() * dt;
    error[2] = WrapAngle(x[2] - measurement_.theta);
    Eigen::Map<Eigen::Vector3d> residual(residuals);
    residual = sqrt_information_ * error;
    if (jacobians != nullptr && jacobians[0] != nullptr) {
      Eigen::Map<Eigen::Matrix<double, 3, 3, Eigen::RowMajor>> jacobian(jacobians[0]);
      jacobian = jacobian_;
    }
    return true;
  }

 private:
  SE2 measurement_;
  Eigen::Matrix3d sqrt_information_;
  Eigen::Matrix3d jacobian_;  // U * de/dx, constant
};

// EDGE_SE3_PRIOR: with D = Z^-1 * X, e = [Rz^T (t - t_z), s * vec(qz^-1 q)], s = -1 when
// (qz^-1 q).w < 0 else 1. With p = qz^-1, vec(p q) = p.w q.vec + q.w p.vec + p.vec x q.vec, so the
// Jacobian with respect to [qx qy qz] is s (p.w I + [p.vec]x) and with respect to qw is s p.vec.
class PosePriorSE3Cost final : public ceres::SizedCostFunction<6, 7> {
 public:
  PosePriorSE3Cost(const SE3& measurement, const Eigen::Matrix<double, 6, 6>& sqrt_information)
      : t_(measurement.t),
        inverse_q_(measurement.q.normalized().conjugate()),
        inverse_rotation_(inverse_q_.toRotationMatrix()),
        sqrt_information_(sqrt_information) {}

  bool Evaluate(double const* const* parameters, double* residuals,
                double** jacobians) const override {
    const Eigen::Map<const Eigen::Vector3d> t(parameters[0]);
    const Eigen::Map<const Eigen::Quaterniond> q(parameters[0] + 3);
    const Eigen::Quaterniond q_error = inverse_q_ * q;
    const double sign = q_error.w() < 0.0 ? -1.0 : 1.0;
    Eigen::Matrix<double, 6, 1> error;
    error.head<3>() = inverse_rotation_ * (t - t_);
    error.tail<3>() = sign * q_error.vec();
    Eigen::Map<Eigen::Matrix<double, 6, 1>> residual(residuals);
    residual = sqrt_information_ * error;
    if (jacobians == nullptr || jacobians[0] == nullptr) return true;
    using Jacobian = Eigen::Matrix<double, 6, 7, Eigen::RowMajor>;
    Jacobian de = Jacobian::Zero();
    de.block<3, 3>(0, 0) = inverse_rotation_;
    const Eigen::Vector3d& p = inverse_q_.vec();
    Eigen::Matrix3d skew;
    skew << 0.0, -p.z(), p.y(), p.z(), 0.0, -p.x(), -p.y(), p.x(), 0.0;
    de.block<3, 3>(3, 3) = sign * (inverse_q_.w() * Eigen::Matrix3d::Identity() + skew);
    de.block<3, 1>(3, 6) = sign * p;
    Eigen::Map<Jacobian> jacobian(jacobians[0]);
    jacobian = sqrt_information_ * de;
    return true;
  }

 private:
  Eigen::Vector3d t_;
  Eigen::Quaterniond inverse_q_;
  Eigen::Matrix3d inverse_rotation_;  // R(Z)^T
  Eigen::Matrix<double, 6, 6> sqrt_information_;
};

}  // namespace

std::unique_ptr<ceres::CostFunction> MakePosePriorSE2Cost(const SE2& measurement,
                                                          const Eigen::Matrix3d& information) {
  const Eigen::Matrix3d sqrt_information = SquareRootInformation<3>(information);
  return std::make_unique<PosePriorSE2Cost>(measurement, sqrt_information);
}

std::unique_ptr<ceres::CostFunction> MakePosePriorSE3Cost(
    const SE3& measurement, const Eigen::Matrix<double, 6, 6>& information) {
  const Eigen::Matrix<double, 6, 6> sqrt_information = SquareRootInformation<6>(information);
  return std::make_unique<PosePriorSE3Cost>(measurement, sqrt_information);
}

FactorType PosePriorSE2Type() {
  FactorType type =
      internal::UnaryShape("pose_prior_se2", kPosePriorSE2Tag, VertexKind::kSE2, 3, 3);
  type.make_cost = [](const Factor& factor) {
    return MakePosePriorSE2Cost(SE2::FromArray(factor.measurement.data()), factor.information);
  };
  type.predict_absolute = internal::PredictMeasuredEntries;
  return type;
}

FactorType PosePriorSE3Type() {
  FactorType type =
      internal::UnaryShape("pose_prior_se3", kPosePriorSE3Tag, VertexKind::kSE3, 7, 6);
  type.carries_se3_offset = true;  // "id offset_id measurement... information..."
  type.normalize_measurement = internal::NormalizeSE3PoseMeasurement;
  type.make_cost = [](const Factor& factor) {
    return MakePosePriorSE3Cost(SE3::FromArray(factor.measurement.data()), factor.information);
  };
  type.predict_absolute = internal::PredictMeasuredEntries;
  return type;
}

}  // namespace cairn
