#ifndef CAIRN_CORE_AUTODIFF_FACTOR_H_
#define CAIRN_CORE_AUTODIFF_FACTOR_H_

#include <functional>
#include <memory>
#include <string>
#include <tuple>
#include <type_traits>
#include <utility>
#include <vector>

#include <ceres/autodiff_cost_function.h>
#include <Eigen/Core>

#include "cairn/core/factor.h"
#include "cairn/core/factor_registry.h"
#include "cairn/core/information.h"
#include "cairn/core/vertex.h"

// Writing a factor as its error function. An error functor takes the vertices' ambient blocks and
// writes the unweighted error:
//
//   struct MyError {
//     template <typename T>
//     bool operator()(const T* x_a, const T* x_b, T* error) const;  // kErrorSize values
//   };
//
// and AutoDiffFactorType makes the whole FactorType: Jacobians by Ceres' automatic differentiation,
// the residual weighted by the factor's square-root information (SquareRootInformation: residual =
// U e, so the sum of squared residuals is chi2). Register it like any other type; the file line
// then uses the default layout (FactorType).

namespace cairn {
namespace internal {

// An error functor with its residual weighted by U, in the form ceres::AutoDiffCostFunction calls:
// operator()(x_1, ..., x_n, residual).
template <typename Error, int kErrorSize>
class WeightedError {
 public:
  WeightedError(Error error, const Eigen::Matrix<double, kErrorSize, kErrorSize>& sqrt_information)
      : error_(std::move(error)), sqrt_information_(sqrt_information) {}

  template <typename... Args>
  bool operator()(Args... args) const {
    constexpr size_t kBlocks = sizeof...(Args) - 1;
    auto pointers = std::forward_as_tuple(args...);
    using T = std::remove_pointer_t<std::tuple_element_t<kBlocks, std::tuple<Args...>>>;
    Eigen::Matrix<T, kErrorSize, 1> error;
    if (!CallError(pointers, error.data(), std::make_index_sequence<kBlocks>())) return false;
    Eigen::Map<Eigen::Matrix<T, kErrorSize, 1>>(std::get<kBlocks>(pointers)) =
        sqrt_information_.template cast<T>() * error;
    return true;
  }

 private:
  template <typename Tuple, typename T, size_t... kIndex>
  bool CallError(const Tuple& pointers, T* error, std::index_sequence<kIndex...>) const {
    return error_(std::get<kIndex>(pointers)..., error);
  }

  Error error_;
  Eigen::Matrix<double, kErrorSize, kErrorSize> sqrt_information_;
};

}  // namespace internal

// The cost of one factor from its error functor: kErrorSize residuals, blocks of kBlockSizes
// (the vertices' ambient sizes, in the factor's vertex order). Null when `information` is not
// kErrorSize x kErrorSize and positive definite (PoseGraph::AddFactor has checked a graph's).
template <typename Error, int kErrorSize, int... kBlockSizes>
std::unique_ptr<ceres::CostFunction> MakeAutoDiffCost(Error error,
                                                      const Eigen::MatrixXd& information) {
  if (information.rows() != kErrorSize || information.cols() != kErrorSize) return nullptr;
  const Eigen::LLT<Eigen::Matrix<double, kErrorSize, kErrorSize>> llt(information);
  if (llt.info() != Eigen::Success) return nullptr;
  using Weighted = internal::WeightedError<Error, kErrorSize>;
  return std::make_unique<ceres::AutoDiffCostFunction<Weighted, kErrorSize, kBlockSizes...>>(
      new Weighted(std::move(error), llt.matrixU()));
}

// A complete FactorType whose error functor `make_error` builds from each factor (usually from its
// measurement). name, tag, vertex_types and measurement_size as in FactorType; error_size is
// kErrorSize; vertex_types must have one variable tag per block, of that block's ambient size
// (checked when the cost is built: GraphProblem's shape check). Set further members (is_absolute,
// predict_forward, parse/write, ...) on the result before registering it.
template <typename Error, int kErrorSize, int... kBlockSizes>
FactorType AutoDiffFactorType(std::string name, std::string tag,
                              std::vector<std::string> vertex_types, int measurement_size,
                              std::function<Error(const Factor&)> make_error) {
  static_assert(kErrorSize > 0 && sizeof...(kBlockSizes) > 0, "an error and at least one block");
  FactorType type;
  type.name = std::move(name);
  type.tag = std::move(tag);
  type.vertex_types = std::move(vertex_types);
  type.measurement_size = measurement_size;
  type.error_size = kErrorSize;
  type.make_cost = [make_error = std::move(make_error)](const Factor& factor) {
    return MakeAutoDiffCost<Error, kErrorSize, kBlockSizes...>(make_error(factor),
                                                               factor.information);
  };
  return type;
}

}  // namespace cairn

#endif  // CAIRN_CORE_AUTODIFF_FACTOR_H_
