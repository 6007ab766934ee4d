#ifndef CAIRN_CORE_POSE_H_
#define CAIRN_CORE_POSE_H_

#include <cmath>

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace cairn {

// Wraps an angle in radians to [-pi, pi); exact (the same bits) for angles already in range.
double WrapAngle(double radians);
// The same for ceres::Jet and other autodiff scalars: a piecewise-constant shift by a multiple of
// 2 pi, so the derivative is 1 everywhere. (For double the overload above is chosen.)
template <typename T>
T WrapAngle(const T& radians) {
  using std::floor;
  const double two_pi = 2.0 * M_PI;
  return radians - two_pi * floor((radians + M_PI) / two_pi);
}

// A planar rigid transform. Parameter layout (g2o, Ceres block): [x y theta], theta in radians.
// A pose X maps points of its local frame into the world frame: p_world = R(theta) p + t.
struct SE2 {
  Eigen::Vector2d t = Eigen::Vector2d::Zero();
  double theta = 0.0;

  SE2() = default;
  SE2(double x, double y, double angle) : t(x, y), theta(angle) {}
  static SE2 FromArray(const double* xyt) { return SE2(xyt[0], xyt[1], xyt[2]); }
  void ToArray(double* xyt) const;

  Eigen::Matrix2d Rotation() const;
  SE2 operator*(const SE2& other) const;  // compose, theta wrapped
  SE2 Inverse() const;
  // this^-1 * other: `other` seen from this pose's frame.
  SE2 Between(const SE2& other) const { return Inverse() * other; }
};

// A 3D rigid transform. Parameter layout (g2o file order, Eigen coeffs()): [x y z qx qy qz qw].
struct SE3 {
  Eigen::Vector3d t = Eigen::Vector3d::Zero();
  Eigen::Quaterniond q = Eigen::Quaterniond::Identity();

  SE3() = default;
  SE3(const Eigen::Vector3d& translation, const Eigen::Quaterniond& rotation)
      : t(translation), q(rotation) {}
  static SE3 FromArray(const double* xyzq);
  void ToArray(double* xyzq) const;

  SE3 operator*(const SE3& other) const;  // compose, quaternion renormalized
  SE3 Inverse() const;
  SE3 Between(const SE3& other) const { return Inverse() * other; }
};

}  // namespace cairn

#endif  // CAIRN_CORE_POSE_H_
