// What the test plugins build their types from, so that each plugin's file says only what it
// tests (its tags, a clash, a failure).
#ifndef CAIRN_TESTS_PLUGINS_TEST_PLUGIN_H_
#define CAIRN_TESTS_PLUGINS_TEST_PLUGIN_H_

#include <cmath>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include <ceres/autodiff_cost_function.h>

#include "cairn/core/factor_plugin.h"

namespace cairn_test_plugins {

// A factor type of the given shape whose make_cost makes no cost (for types that are only
// registered, never solved).
inline cairn::FactorType ShapeOnly(const char* name, const char* tag,
                                   std::vector<std::string> vertex_types, int measurement_size,
                                   int error_size) {
  cairn::FactorType type;
  type.name = name;
  type.tag = tag;
  type.vertex_types = std::move(vertex_types);
  type.measurement_size = measurement_size;
  type.error_size = error_size;
  type.make_cost = [](const cairn::Factor&) { return std::unique_ptr<ceres::CostFunction>(); };
  return type;
}

// Residual sqrt(information) * (x[0] - m) on a block of kBlockSize values, m the factor's one
// measurement value.
struct FirstValueError {
  template <typename T>
  bool operator()(const T* x, T* residual) const {
    residual[0] = sqrt_information * (x[0] - measured);
    return true;
  }
  double measured;
  double sqrt_information;
};

// A unary factor type on `vertex_tag` (a block of kBlockSize values) with the cost above.
template <int kBlockSize>
cairn::FactorType FirstValueFactorType(const char* name, const char* tag, const char* vertex_tag) {
  cairn::FactorType type = ShapeOnly(name, tag, {vertex_tag}, 1, 1);
  type.make_cost = [](const cairn::Factor& factor) -> std::unique_ptr<ceres::CostFunction> {
    return std::make_unique<ceres::AutoDiffCostFunction<FirstValueError, 1, kBlockSize>>(
        new FirstValueError{factor.measurement[0], std::sqrt(factor.information(0, 0))});
  };
  return type;
}

}  // namespace cairn_test_plugins

#endif  // CAIRN_TESTS_PLUGINS_TEST_PLUGIN_H_
