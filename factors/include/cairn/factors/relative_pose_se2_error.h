#ifndef CAIRN_FACTORS_RELATIVE_POSE_SE2_ERROR_H_
#define CAIRN_FACTORS_RELATIVE_POSE_SE2_ERROR_H_

#include <cmath>

#include <ceres/jet.h>
#include <Eigen/Core>

#include "cairn/core/pose.h"

namespace cairn {

// Autodiff functor of g2o's SE2 error e = [t, wrap(theta)] of Z^-1 * (Xa^-1 * Xb), weighted by
// the upper Cholesky factor of the information. Blocks Xa, Xb: [x y theta].
class RelativePoseSE2Error {
 public:
  RelativePoseSE2Error(const Eigen::Vector3d& measurement, const Eigen::Matrix3d& sqrt_information)
      : measurement_(measurement), sqrt_information_(sqrt_information) {}

  template <typename T>
  bool operator()(const T* a, const T* b, T* residual) const {
    using std::cos;
    using std::sin;
    // Xa^-1 * Xb
    const T ca = cos(a[2]), sa = sin(a[2]);
    const T dx = b[0] - a[0], dy = b[1] - a[1];
    const T ab_x = ca * dx + sa * dy;
    const T ab_y = -sa * dx + ca * dy;
    // Z^-1 * (Xa^-1 * Xb)
    const double cz = std::cos(measurement_[2]), sz = std::sin(measurement_[2]);
    const T ex = cz * (ab_x - measurement_[0]) + sz * (ab_y - measurement_[1]);
    const T ey = -sz * (ab_x - measurement_[0]) + cz * (ab_y - measurement_[1]);
    const T et = WrapAngle(b[2] - a[2] - measurement_[2]);
    for (int i = 0; i < 3; ++i) {
      residual[i] = sqrt_information_(i, 0) * ex + sqrt_information_(i, 1) * ey +
                    sqrt_information_(i, 2) * et;
    }
    return true;
  }

 private:
  Eigen::Vector3d measurement_;
  Eigen::Matrix3d sqrt_information_;
};

}  // namespace cairn

#endif  // CAIRN_FACTORS_RELATIVE_POSE_SE2_ERROR_H_
