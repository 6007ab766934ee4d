#include "cairn/core/pose.h"

#include <cmath>

namespace cairn {

double WrapAngle(double radians) {
  if (radians >= -M_PI && radians < M_PI) return radians;  // exact: no rounding in range
  double wrapped = std::remainder(radians, 2.0 * M_PI);    // in [-pi, pi]
  if (wrapped >= M_PI) wrapped -= 2.0 * M_PI;
  if (wrapped < -M_PI) wrapped = -M_PI;  // only if rounding pushed it below
  return wrapped;
}

void SE2::ToArray(double* xyt) const {
  xyt[0] = t.x();
  xyt[1] = t.y();
  xyt[2] = theta;
}

Eigen::Matrix2d SE2::Rotation() const {
  const double c = std::cos(theta), s = std::sin(theta);
  Eigen::Matrix2d r;
  r << c, -s, s, c;
  return r;
}

SE2 SE2::operator*(const SE2& other) const {
  const Eigen::Vector2d translation = t + Rotation() * other.t;
  return SE2(translation.x(), translation.y(), WrapAngle(theta + other.theta));
}

SE2 SE2::Inverse() const {
  const Eigen::Vector2d translation = -(Rotation().transpose() * t);
  return SE2(translation.x(), translation.y(), WrapAngle(-theta));
}

SE3 SE3::FromArray(const double* xyzq) {
  return SE3(Eigen::Vector3d(xyzq[0], xyzq[1], xyzq[2]),
             Eigen::Quaterniond(xyzq[6], xyzq[3], xyzq[4], xyzq[5]));
}

void SE3::ToArray(double* xyzq) const {
  for (int i = 0; i < 3; ++i) xyzq[i] = t[i];
  for (int i = 0; i < 4; ++i) xyzq[3 + i] = q.coeffs()[i];
}

SE3 SE3::operator*(const SE3& other) const {
  return SE3(t + q * other.t, (q * other.q).normalized());
}

SE3 SE3::Inverse() const {
  const Eigen::Quaterniond inverse = q.conjugate();
  return SE3(-(inverse * t), inverse);
}

}  // namespace cairn
