// A working plugin with two factor types, TEST_PLUGIN_A and TEST_PLUGIN_B: a unary SE2 factor
// whose residual is sqrt(information) * (x - m), m the one measurement value.
#include <cmath>
#include <memory>

#include <ceres/autodiff_cost_function.h>

#include "cairn/core/factor_plugin.h"

namespace {

struct XError {
  template <typename T>
  bool operator()(const T* pose, T* residual) const {
    residual[0] = sqrt_information * (pose[0] - measured_x);
    return true;
  }
  double measured_x;
  double sqrt_information;
};

cairn::FactorType XType(const char* tag) {
  cairn::FactorType type;
  type.name = "test_x";
  type.tag = tag;
  type.vertex_types = {cairn::kVertexSE2Tag};
  type.measurement_size = 1;
  type.error_size = 1;
  type.make_cost = [](const cairn::Factor& factor) -> std::unique_ptr<ceres::CostFunction> {
    return std::make_unique<ceres::AutoDiffCostFunction<XError, 1, 3>>(
        new XError{factor.measurement[0], std::sqrt(factor.information(0, 0))});
  };
  return type;
}

cairn::Status RegisterTestFactors(cairn::FactorRegistry* registry) {
  CAIRN_RETURN_IF_ERROR(registry->Register(XType("TEST_PLUGIN_A")));
  return registry->Register(XType("TEST_PLUGIN_B"));
}

}  // namespace

CAIRN_FACTOR_PLUGIN("good", RegisterTestFactors)
