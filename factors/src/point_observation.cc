#include "cairn/factors/point_observation.h"

#include <cmath>

#include <ceres/autodiff_cost_function.h>
#include <ceres/sized_cost_function.h>
#include <Eigen/Cholesky>
#include <Eigen/Geometry>

#include "cairn/core/vertex.h"
#include "cairn/factors/point_variables.h"
#include "factor_type_util.h"

namespace cairn {

// ---------------------------------------------------------------------------------------------
// EDGE_SE2_XY.

namespace {

// With d = p - t and a = R(theta)^T d, e = a - z:
//   d e / d t = -R^T,   d e / d theta = [a_y, -a_x],   d e / d p = R^T.
class PointObservationSE2Cost final : public ceres::SizedCostFunction<2, 3, 2> {
 public:
  PointObservationSE2Cost(const Eigen::Vector2d& measurement,
                          const Eigen::Matrix2d& sqrt_information)
      : measurement_(measurement), sqrt_information_(sqrt_information) {}

  bool Evaluate(double const* const* parameters, double* residuals,
                double** jacobians) const override {
    const double* pose = parameters[0];
    const double* point = parameters[1];
    const double c = std::cos(pose[2]), s = std::sin(pose[2]);
    const Eigen::Matrix2d rotation_t = (Eigen::Matrix2d() << c, s, -s, c).finished();
    const Eigen::Vector2d local =
        rotation_t * Eigen::Vector2d(point[0] - pose[0], point[1] - pose[1]);
    Eigen::Map<Eigen::Vector2d> residual(residuals);
    residual = sqrt_information_ * (local - measurement_);
    if (jacobians == nullptr) return true;
    if (jacobians[0] != nullptr) {
      Eigen::Matrix<double, 2, 3> error_jacobian;
      error_jacobian.leftCols<2>() = -rotation_t;
      error_jacobian.col(2) = Eigen::Vector2d(local.y(), -local.x());
      Eigen::Map<Eigen::Matrix<double, 2, 3, Eigen::RowMajor>> jacobian(jacobians[0]);
      jacobian = sqrt_information_ * error_jacobian;
    }
    if (jacobians[1] != nullptr) {
      Eigen::Map<Eigen::Matrix<double, 2, 2, Eigen::RowMajor>> jacobian(jacobians[1]);
      jacobian = sqrt_information_ * rotation_t;
    }
    return true;
  }

 private:
  Eigen::Vector2d measurement_;
  Eigen::Matrix2d sqrt_information_;
};

}  // namespace

std::unique_ptr<ceres::CostFunction> MakePointObservationSE2Cost(
    const Eigen::Vector2d& measurement, const Eigen::Matrix2d& information) {
  const Eigen::Matrix2d sqrt_information = information.llt().matrixU();
  return std::make_unique<PointObservationSE2Cost>(measurement, sqrt_information);
}

FactorType PointObservationSE2Type() {
  FactorType type = internal::FactorShape("point_observation_se2", kPointObservationSE2Tag,
                                          {kVertexSE2Tag, kPointXYTag}, 2, 2);
  type.make_cost = [](const Factor& factor) {
    return MakePointObservationSE2Cost(
        Eigen::Vector2d(factor.measurement[0], factor.measurement[1]), factor.information);
  };
  type.predict_forward = [](const Factor& factor, const double* pose, double* point) {
    const double c = std::cos(pose[2]), s = std::sin(pose[2]);
    const double* z = factor.measurement.data();
    point[0] = pose[0] + c * z[0] - s * z[1];
    point[1] = pose[1] + s * z[0] + c * z[1];
  };
  return type;
}

// ---------------------------------------------------------------------------------------------
// EDGE_SE3_TRACKXYZ.

namespace {

struct PointObservationSE3Error {
  template <typename T>
  bool operator()(const T* pose, const T* point, T* residuals) const {
    using Vector3 = Eigen::Matrix<T, 3, 1>;
    const Eigen::Map<const Vector3> t(pose);
    const Eigen::Map<const Eigen::Quaternion<T>> q(pose + 3);  // coeffs order x y z w
    const Vector3 local = q.conjugate() * (Eigen::Map<const Vector3>(point) - t);
    Eigen::Map<Vector3> residual(residuals);
    residual = sqrt_information.cast<T>() * (local - measurement.cast<T>());
    return true;
  }

  Eigen::Vector3d measurement;
  Eigen::Matrix3d sqrt_information;
};

}  // namespace

std::unique_ptr<ceres::CostFunction> MakePointObservationSE3Cost(
    const Eigen::Vector3d& measurement, const Eigen::Matrix3d& information) {
  auto* error = new PointObservationSE3Error{measurement, information.llt().matrixU()};
  return std::make_unique<ceres::AutoDiffCostFunction<PointObservationSE3Error, 3, 7, 3>>(error);
}

FactorType PointObservationSE3Type() {
  FactorType type = internal::FactorShape("point_observation_se3", kPointObservationSE3Tag,
                                          {kVertexSE3Tag, kPointXYZTag}, 3, 3);
  type.carries_se3_offset = true;
  type.make_cost = [](const Factor& factor) {
    return MakePointObservationSE3Cost(Eigen::Map<const Eigen::Vector3d>(factor.measurement.data()),
                                       factor.information);
  };
  type.predict_forward = [](const Factor& factor, const double* pose, double* point) {
    const Eigen::Quaterniond q(pose[6], pose[3], pose[4], pose[5]);
    const Eigen::Map<const Eigen::Vector3d> z(factor.measurement.data());
    Eigen::Map<Eigen::Vector3d> p(point);
    p = Eigen::Vector3d(pose[0], pose[1], pose[2]) + q * z;
  };
  return type;
}

}  // namespace cairn
