#include "cairn/factors/point_observation_se3.h"

#include <ceres/autodiff_cost_function.h>
#include <Eigen/Cholesky>
#include <Eigen/Geometry>

#include "cairn/core/vertex.h"
#include "cairn/factors/point_variables.h"
#include "factor_type_util.h"

namespace cairn {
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
