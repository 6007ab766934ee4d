#include "range_beacon.h"

#include <cmath>

#include <ceres/sized_cost_function.h>

#include "cairn/core/vertex.h"

namespace cairn_examples {
namespace {

// With d = p - t and n = |d|: e = n - r, d e / d t = -d^T / n, d e / d theta = 0,
// d e / d p = d^T / n.
class RangeCost final : public ceres::SizedCostFunction<1, 3, 2> {
 public:
  RangeCost(double range, double sqrt_information)
      : range_(range), sqrt_information_(sqrt_information) {}

  bool Evaluate(double const* const* parameters, double* residuals,
                double** jacobians) const override {
    const double dx = parameters[1][0] - parameters[0][0];
    const double dy = parameters[1][1] - parameters[0][1];
    const double distance = std::hypot(dx, dy);
    residuals[0] = sqrt_information_ * (distance - range_);
    if (jacobians == nullptr) return true;
    const double scale = distance > 0.0 ? sqrt_information_ / distance : 0.0;
    if (jacobians[0] != nullptr) {
      jacobians[0][0] = -scale * dx;
      jacobians[0][1] = -scale * dy;
      jacobians[0][2] = 0.0;
    }
    if (jacobians[1] != nullptr) {
      jacobians[1][0] = scale * dx;
      jacobians[1][1] = scale * dy;
    }
    return true;
  }

 private:
  double range_;
  double sqrt_information_;
};

}  // namespace

cairn::VariableType BeaconVariableType() {
  return cairn::EuclideanVariableType("beacon", kBeaconTag, 2);
}

cairn::FactorType RangeFactorType() {
  cairn::FactorType type;
  type.name = "range_se2_beacon";
  type.tag = kRangeTag;
  type.vertex_types = {cairn::kVertexSE2Tag, kBeaconTag};
  type.measurement_size = 1;
  type.error_size = 1;
  type.make_cost = [](const cairn::Factor& factor) {
    return MakeRangeCost(factor.measurement[0], factor.information(0, 0));
  };
  return type;
}

std::unique_ptr<ceres::CostFunction> MakeRangeCost(double range, double information) {
  return std::make_unique<RangeCost>(range, std::sqrt(information));
}

cairn::Status RegisterRangeBeacon(cairn::FactorRegistry* registry) {
  CAIRN_RETURN_IF_ERROR(registry->Register(BeaconVariableType()));
  return registry->Register(RangeFactorType());
}

}  // namespace cairn_examples
