#ifndef CAIRN_FACTORS_RELATIVE_POSE_SE3_ERROR_H_
#define CAIRN_FACTORS_RELATIVE_POSE_SE3_ERROR_H_

#include <ceres/jet.h>
#include <Eigen/Core>
#include <Eigen/Geometry>

namespace cairn {

// Autodiff functor of g2o's SE3 error: D = Z^-1 * (Xa^-1 * Xb), e = [D.t, D.q.vec()] with the
// sign of D.q chosen so that w >= 0; residual = U e with information = U^T U.
// Blocks Xa, Xb: [x y z qx qy qz qw] (unit quaternions, kept so by the SE3 manifold).
class RelativePoseSE3Error {
 public:
  RelativePoseSE3Error(const Eigen::Vector3d& t, const Eigen::Quaterniond& q,
                       const Eigen::Matrix<double, 6, 6>& sqrt_information)
      : inverse_q_(q.conjugate()), t_(t), sqrt_information_(sqrt_information) {}

  template <typename T>
  bool operator()(const T* a, const T* b, T* residual) const {
    const Eigen::Map<const Eigen::Matrix<T, 3, 1>> ta(a), tb(b);
    const Eigen::Map<const Eigen::Quaternion<T>> qa(a + 3), qb(b + 3);
    const Eigen::Quaternion<T> inverse_qa = qa.conjugate();
    // Xa^-1 * Xb
    const Eigen::Matrix<T, 3, 1> t_ab = inverse_qa * (tb - ta);
    const Eigen::Quaternion<T> q_ab = inverse_qa * qb;
    // Z^-1 * (Xa^-1 * Xb)
    const Eigen::Quaternion<T> inverse_qz = inverse_q_.cast<T>();
    Eigen::Matrix<T, 6, 1> error;
    error.template head<3>() = inverse_qz * (t_ab - t_.cast<T>());
    const Eigen::Quaternion<T> q_error = inverse_qz * q_ab;
    error.template tail<3>() = q_error.w() < T(0) ? (-q_error.vec()).eval() : q_error.vec();
    Eigen::Map<Eigen::Matrix<T, 6, 1>> weighted(residual);
    weighted = sqrt_information_.cast<T>() * error;
    return true;
  }

 private:
  Eigen::Quaterniond inverse_q_;
  Eigen::Vector3d t_;
  Eigen::Matrix<double, 6, 6> sqrt_information_;
};

}  // namespace cairn

#endif  // CAIRN_FACTORS_RELATIVE_POSE_SE3_ERROR_H_
