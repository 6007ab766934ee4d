#ifndef CAIRN_EXAMPLES_CUSTOM_FACTOR_PLANAR_MOTION_ERROR_H_
#define CAIRN_EXAMPLES_CUSTOM_FACTOR_PLANAR_MOTION_ERROR_H_

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace cairn_examples {

// Autodiff functor of the planar-motion constraint between two SE3 poses a, b of a ground
// vehicle on a flat floor (body frame: x forward, y left, z up = the floor normal). Seen from
// a, b is at the same height and has the same up axis; its position in the plane and its
// heading are free. With D = Xa^-1 * Xb and up = D.R * [0 0 1]:
//   e = [D.t.z, up.x, up.y]
// metres of height change, and the tilt of b's up axis in a's frame: [sin pitch, -sin roll] of D
// for a single-axis tilt. Smooth everywhere; zero also for an upside-down b (up = -z), which
// only a wrong initial guess can reach. The error alone: cairn weights it by the square-root
// information (AutoDiffFactorType). Blocks Xa, Xb: [x y z qx qy qz qw] (unit quaternions, kept so
// by the SE3 manifold).
struct PlanarMotionError {
  template <typename T>
  bool operator()(const T* a, const T* b, T* error) const {
    const Eigen::Map<const Eigen::Matrix<T, 3, 1>> ta(a), tb(b);
    const Eigen::Map<const Eigen::Quaternion<T>> qa(a + 3), qb(b + 3);
    const Eigen::Quaternion<T> inverse_qa = qa.conjugate();
    const Eigen::Matrix<T, 3, 1> t_ab = inverse_qa * (tb - ta);
    const Eigen::Matrix<T, 3, 1> up = inverse_qa * (qb * Eigen::Matrix<T, 3, 1>::UnitZ());
    error[0] = t_ab.z();
    error[1] = up.x();
    error[2] = up.y();
    return true;
  }
};

}  // namespace cairn_examples

#endif  // CAIRN_EXAMPLES_CUSTOM_FACTOR_PLANAR_MOTION_ERROR_H_
