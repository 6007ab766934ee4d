#ifndef CAIRN_CORE_MANIFOLDS_H_
#define CAIRN_CORE_MANIFOLDS_H_

#include <memory>

#include <ceres/manifold.h>
#include <ceres/product_manifold.h>

namespace cairn {

// SE2 over [x y theta]: Euclidean in x, y; theta + delta wrapped to [-pi, pi).
// Minus returns the wrapped angle difference, so Minus(Plus(x, d), x) == d for |d_theta| < pi.
class SE2Manifold final : public ceres::Manifold {
 public:
  int AmbientSize() const override { return 3; }
  int TangentSize() const override { return 3; }
  bool Plus(const double* x, const double* delta, double* x_plus_delta) const override;
  bool PlusJacobian(const double* x, double* jacobian) const override;
  bool Minus(const double* y, const double* x, double* y_minus_x) const override;
  bool MinusJacobian(const double* x, double* jacobian) const override;
};

// SE3 over [x y z qx qy qz qw]: translation Euclidean, rotation on Eigen's quaternion manifold
// (Ceres: q (+) d = [sin|d| d/|d|, cos|d|] * q, a left-multiplied exponential map).
using SE3Manifold =
    ceres::ProductManifold<ceres::EuclideanManifold<3>, ceres::EigenQuaternionManifold>;

}  // namespace cairn

#endif  // CAIRN_CORE_MANIFOLDS_H_
