#ifndef CAIRN_FACTORS_RELATIVE_POSE_SE3_ANALYTIC_H_
#define CAIRN_FACTORS_RELATIVE_POSE_SE3_ANALYTIC_H_

#include <ceres/sized_cost_function.h>
#include <Eigen/Core>
#include <Eigen/Geometry>

namespace cairn {

// g2o's SE3 error with hand-derived Jacobians: the same residual as RelativePoseSE3Error
// (D = Z^-1 * (Xa^-1 * Xb), e = [D.t, D.q.vec()] with D.q.w >= 0, residual = U e) for unit
// quaternions. Jacobians are with respect to the ambient blocks [x y z qx qy qz qw]; they agree
// with the autodiff functor's along the unit sphere, which is all the SE3 manifold uses.
class RelativePoseSE3AnalyticCost final : public ceres::SizedCostFunction<6, 7, 7> {
 public:
  RelativePoseSE3AnalyticCost(const Eigen::Vector3d& t, const Eigen::Quaterniond& q,
                              const Eigen::Matrix<double, 6, 6>& sqrt_information);

  bool Evaluate(double const* const* parameters, double* residuals,
                double** jacobians) const override;

 private:
  Eigen::Vector3d t_;
  Eigen::Quaterniond inverse_q_;
  Eigen::Matrix3d inverse_rotation_;  // R(Z)^T
  Eigen::Matrix<double, 6, 6> sqrt_information_;
};

}  // namespace cairn

#endif  // CAIRN_FACTORS_RELATIVE_POSE_SE3_ANALYTIC_H_
