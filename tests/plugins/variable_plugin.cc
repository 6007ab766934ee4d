// A working plugin with a variable type and a factor on it: VERTEX_TEST_X, one value x (a 1D
// variable, Euclidean), and TEST_X_PRIOR "id m" + 1 information entry, an absolute prior with
// residual sqrt(information) * (x - m). With CAIRN_TEST_CLASH_WITH_BUILTIN it also registers a
// variable tagged VERTEX_XY, which a registry with the built-ins already has: loading it there
// must register nothing.
#include <cmath>
#include <memory>

#include <ceres/autodiff_cost_function.h>

#include "cairn/core/factor_plugin.h"

namespace {

struct XPriorError {
  template <typename T>
  bool operator()(const T* x, T* residual) const {
    residual[0] = sqrt_information * (x[0] - measured_x);
    return true;
  }
  double measured_x;
  double sqrt_information;
};

cairn::VariableType XVariable(const char* tag) {
  cairn::VariableType type;
  type.name = "test_x";
  type.tag = tag;
  type.ambient_size = 1;
  type.tangent_size = 1;
  return type;
}

cairn::FactorType XPrior() {
  cairn::FactorType type;
  type.name = "test_x_prior";
  type.tag = "TEST_X_PRIOR";
  type.vertex_types = {"VERTEX_TEST_X"};
  type.measurement_size = 1;
  type.error_size = 1;
  type.is_absolute = true;
  type.make_cost = [](const cairn::Factor& factor) -> std::unique_ptr<ceres::CostFunction> {
    return std::make_unique<ceres::AutoDiffCostFunction<XPriorError, 1, 1>>(
        new XPriorError{factor.measurement[0], std::sqrt(factor.information(0, 0))});
  };
  return type;
}

cairn::Status RegisterTestVariable(cairn::FactorRegistry* registry) {
  CAIRN_RETURN_IF_ERROR(registry->Register(XVariable("VERTEX_TEST_X")));
#ifdef CAIRN_TEST_CLASH_WITH_BUILTIN
  CAIRN_RETURN_IF_ERROR(registry->Register(XVariable("VERTEX_XY")));
#endif
  return registry->Register(XPrior());
}

}  // namespace

CAIRN_FACTOR_PLUGIN("variable", RegisterTestVariable)
