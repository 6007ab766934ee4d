#include "cairn/factors/relative_pose_se3_analytic.h"

namespace cairn {
namespace {

using Matrix34 = Eigen::Matrix<double, 3, 4>;
using Matrix44 = Eigen::Matrix<double, 4, 4>;

Eigen::Matrix3d Skew(const Eigen::Vector3d& v) {
  Eigen::Matrix3d m;
  m << 0.0, -v.z(), v.y(), v.z(), 0.0, -v.x(), -v.y(), v.x(), 0.0;
  return m;
}

// p (x) q = Left(p) q = Right(q) p, quaternions as Eigen coeffs [x y z w] (Hamilton product).
Matrix44 Left(const Eigen::Quaterniond& p) {
  Matrix44 m;
  m.topLeftCorner<3, 3>() = p.w() * Eigen::Matrix3d::Identity() + Skew(p.vec());
  m.topRightCorner<3, 1>() = p.vec();
  m.bottomLeftCorner<1, 3>() = -p.vec().transpose();
  m(3, 3) = p.w();
  return m;
}

Matrix44 Right(const Eigen::Quaterniond& q) {
  Matrix44 m;
  m.topLeftCorner<3, 3>() = q.w() * Eigen::Matrix3d::Identity() - Skew(q.vec());
  m.topRightCorner<3, 1>() = q.vec();
  m.bottomLeftCorner<1, 3>() = -q.vec().transpose();
  m(3, 3) = q.w();
  return m;
}

}  // namespace

RelativePoseSE3AnalyticCost::RelativePoseSE3AnalyticCost(
    const Eigen::Vector3d& t, const Eigen::Quaterniond& q,
    const Eigen::Matrix<double, 6, 6>& sqrt_information)
    : t_(t),
      inverse_q_(q.conjugate()),
      inverse_rotation_(q.conjugate().toRotationMatrix()),
      sqrt_information_(sqrt_information) {}

bool RelativePoseSE3AnalyticCost::Evaluate(double const* const* parameters, double* residuals,
                                           double** jacobians) const {
  const Eigen::Map<const Eigen::Vector3d> ta(parameters[0]), tb(parameters[1]);
  const Eigen::Map<const Eigen::Quaterniond> qa(parameters[0] + 3), qb(parameters[1] + 3);
  const Eigen::Vector3d d = tb - ta;
  const Eigen::Vector3d u = qa.vec();
  const double w = qa.w();
  // Ra^T d = d - 2w (u x d) + 2 u x (u x d) for unit qa.
  const Eigen::Vector3d u_cross_d = u.cross(d);
  const Eigen::Vector3d t_ab = d - 2.0 * w * u_cross_d + 2.0 * u.cross(u_cross_d);
  const Eigen::Quaterniond inverse_qa = qa.conjugate();
  const Eigen::Quaterniond q_error = inverse_q_ * (inverse_qa * qb);
  const double sign = q_error.w() < 0.0 ? -1.0 : 1.0;
  Eigen::Matrix<double, 6, 1> error;
  error.head<3>() = inverse_rotation_ * (t_ab - t_);
  error.tail<3>() = sign * q_error.vec();
  Eigen::Map<Eigen::Matrix<double, 6, 1>> weighted(residuals);
  weighted = sqrt_information_ * error;
  if (jacobians == nullptr) return true;

  using Jacobian = Eigen::Matrix<double, 6, 7, Eigen::RowMajor>;
  const Eigen::Matrix3d rz_ra = inverse_rotation_ * inverse_qa.toRotationMatrix();  // Rz^T Ra^T
  if (jacobians[0] != nullptr) {
    Jacobian de = Jacobian::Zero();
    de.block<3, 3>(0, 0) = -rz_ra;
    // d(Ra^T d)/d[u w]: 2w[d]x + 2 u d^T + 2 (u.d) I - 4 d u^T, and -2 (u x d).
    Matrix34 dt_dq;
    dt_dq.leftCols<3>() = 2.0 * w * Skew(d) + 2.0 * u * d.transpose() +
                          2.0 * u.dot(d) * Eigen::Matrix3d::Identity() - 4.0 * d * u.transpose();
    dt_dq.col(3) = -2.0 * u_cross_d;
    de.block<3, 4>(0, 3) = inverse_rotation_ * dt_dq;
    // q_error = Left(qz^-1) Right(qb) conj(qa); conj flips the vector part.
    Matrix44 dq = Left(inverse_q_) * Right(qb);
    dq.leftCols<3>() *= -1.0;
    de.block<3, 4>(3, 3) = sign * dq.topRows<3>();
    Eigen::Map<Jacobian> jacobian(jacobians[0]);
    jacobian = sqrt_information_ * de;
  }
  if (jacobians[1] != nullptr) {
    Jacobian de = Jacobian::Zero();
    de.block<3, 3>(0, 0) = rz_ra;
    de.block<3, 4>(3, 3) = sign * Left(inverse_q_ * inverse_qa).topRows<3>();
    Eigen::Map<Jacobian> jacobian(jacobians[1]);
    jacobian = sqrt_information_ * de;
  }
  return true;
}

}  // namespace cairn
