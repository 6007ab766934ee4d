#include "cairn/solvers/jacobian_check.h"

#include <memory>
#include <string>
#include <vector>

#include <ceres/gradient_checker.h>

#include "cairn/solvers/graph_problem.h"

namespace cairn {

Status CheckFactorJacobians(const PoseGraph& graph, size_t factor_index,
                            double relative_precision) {
  if (factor_index >= graph.factors().size()) {
    return Status::InvalidArgument("no factor " + std::to_string(factor_index) +
                                   " (the graph has " + std::to_string(graph.factors().size()) +
                                   ")");
  }
  const Factor& factor = graph.factors()[factor_index];
  const FactorType* found = graph.registry().Find(factor.tag);
  if (found == nullptr) return Status::InvalidArgument("unknown factor tag '" + factor.tag + "'");
  const FactorType& type = *found;
  const std::unique_ptr<ceres::CostFunction> cost = type.make_cost(factor);
  if (cost == nullptr)
    return Status::Internal(factor.tag + ": make_cost returned no cost function");
  CAIRN_RETURN_IF_ERROR(internal::CheckCostShape(graph.registry(), type, *cost));

  // The vertices' variable types' manifolds, as the optimizer uses them (null: Euclidean).
  std::vector<const ceres::Manifold*> manifolds;
  std::vector<const double*> blocks;
  for (VertexId id : factor.vertices) {
    const Vertex& vertex = *graph.FindVertex(id);
    manifolds.push_back(graph.VariableTypeOf(vertex).manifold.get());
    blocks.push_back(vertex.estimate.data());
  }
  const ceres::GradientChecker checker(cost.get(), &manifolds, ceres::NumericDiffOptions());
  // ProbeResults only on failure: its Eigen members are allocated by Ceres' code and freed here,
  // which ASan builds (EIGEN_MALLOC_ALREADY_ALIGNED, CMakeLists.txt) must not mix on success paths.
  if (checker.Probe(blocks.data(), relative_precision, nullptr)) return Status::Ok();
  ceres::GradientChecker::ProbeResults results;
  checker.Probe(blocks.data(), relative_precision, &results);
  if (!results.return_value) {
    return Status::FailedPrecondition(factor.tag +
                                      ": the cost could not be evaluated at the estimates");
  }
  return Status::FailedPrecondition(
      factor.tag + ": Jacobians differ from numeric differentiation by up to " +
      std::to_string(results.maximum_relative_error) + " (relative):\n" + results.error_log);
}

}  // namespace cairn
