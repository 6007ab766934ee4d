#include "cairn/factors/position_prior.h"

#include <ceres/sized_cost_function.h>

#include "cairn/core/information.h"
#include "factor_type_util.h"

namespace cairn {
namespace {

// e = t - z over the first kDim entries of a pose block of kAmbient values; the Jacobian is the
// constant [U 0]: the rotation coordinates do not enter.
template <int kDim, int kAmbient>
class PositionPriorCost final : public ceres::SizedCostFunction<kDim, kAmbient> {
 public:
  using Vector = Eigen::Matrix<double, kDim, 1>;
  using Matrix = Eigen::Matrix<double, kDim, kDim>;

  PositionPriorCost(const Vector& measurement, const Matrix& sqrt_information)
      : measurement_(measurement), sqrt_information_(sqrt_information) {}

  bool Evaluate(double const* const* parameters, double* residuals,
                double** jacobians) const override {
    const Eigen::Map<const Vector> t(parameters[0]);
    Eigen::Map<Vector> residual(residuals);
    residual = sqrt_information_ * (t - measurement_);
    if (jacobians != nullptr && jacobians[0] != nullptr) {
      Eigen::Map<Eigen::Matrix<double, kDim, kAmbient, Eigen::RowMajor>> jacobian(jacobians[0]);
      jacobian.setZero();
      jacobian.template leftCols<kDim>() = sqrt_information_;
    }
    return true;
  }

 private:
  Vector measurement_;
  Matrix sqrt_information_;
};

}  // namespace

std::unique_ptr<ceres::CostFunction> MakePositionPriorSE2Cost(const Eigen::Vector2d& measurement,
                                                              const Eigen::Matrix2d& information) {
  const Eigen::Matrix2d sqrt_information = SquareRootInformation<2>(information);
  return std::make_unique<PositionPriorCost<2, 3>>(measurement, sqrt_information);
}

std::unique_ptr<ceres::CostFunction> MakePositionPriorSE3Cost(const Eigen::Vector3d& measurement,
                                                              const Eigen::Matrix3d& information) {
  const Eigen::Matrix3d sqrt_information = SquareRootInformation<3>(information);
  return std::make_unique<PositionPriorCost<3, 7>>(measurement, sqrt_information);
}

FactorType PositionPriorSE2Type() {
  FactorType type =
      internal::UnaryShape("position_prior_se2", kPositionPriorSE2Tag, VertexKind::kSE2, 2, 2);
  type.position_only = true;
  type.make_cost = [](const Factor& factor) {
    return MakePositionPriorSE2Cost(Eigen::Vector2d(factor.measurement[0], factor.measurement[1]),
                                    factor.information);
  };
  type.predict_absolute = internal::PredictMeasuredEntries;
  return type;
}

FactorType PositionPriorSE3Type() {
  FactorType type =
      internal::UnaryShape("position_prior_se3", kPositionPriorSE3Tag, VertexKind::kSE3, 3, 3);
  type.position_only = true;
  type.carries_se3_offset = true;
  type.make_cost = [](const Factor& factor) {
    return MakePositionPriorSE3Cost(
        Eigen::Vector3d(factor.measurement[0], factor.measurement[1], factor.measurement[2]),
        factor.information);
  };
  type.predict_absolute = internal::PredictMeasuredEntries;
  return type;
}

}  // namespace cairn
