#include "hierarchy_impl.h"

#include <algorithm>
#include <numeric>
#include <string>
#include <utility>
#include <vector>

#include "cairn/core/robust_kernel.h"

namespace cairn {

Status PoseHierarchy::Impl::AddVertex(VertexId id, const double* estimate, bool fixed) {
  CAIRN_RETURN_IF_ERROR(graph0.AddVertex(id, kind, estimate, fixed));
  Level& l0 = levels[0];
  Node node;
  node.id = id;
  node.pose = graph0.FindVertex(id)->estimate;
  node.fixed = fixed;
  l0.index.emplace(id, static_cast<int>(l0.nodes.size()));
  l0.nodes.push_back(std::move(node));
  pending_nodes.push_back(static_cast<int>(l0.nodes.size()) - 1);
  ++l0.structure;
  ++version;
  return Status::Ok();
}

Status PoseHierarchy::Impl::AddFactor(const Factor& factor) {
  CAIRN_RETURN_IF_ERROR(graph0.AddFactor(factor));
  const FactorType* type = registry->Find(factor.tag);
  Level& l0 = levels[0];
  Edge edge;
  edge.factor = graph0.factors().back();
  edge.cost = type->make_cost(edge.factor);
  if (edge.cost == nullptr) return Status::Internal(factor.tag + ": make_cost returned null");
  edge.loss = MakeLossFunction(edge.factor.robust);
  edge.absolute = type->is_absolute;
  edge.position_only = type->position_only;
  const int e = static_cast<int>(l0.edges.size());
  for (VertexId id : factor.vertices) {
    const int n = l0.index.at(id);
    edge.nodes.push_back(n);
    l0.nodes[n].edges.push_back(e);
  }
  l0.edges.push_back(std::move(edge));
  pending_edges.push_back(e);
  ++l0.structure;
  ++version;
  return Status::Ok();
}

Status PoseHierarchy::Impl::InsertGraph(const PoseGraph& graph) {
  std::vector<int> order(graph.vertices().size());
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(),
            [&](int a, int b) { return graph.vertices()[a].id < graph.vertices()[b].id; });
  std::vector<int> position(graph.vertices().size());
  for (size_t i = 0; i < order.size(); ++i) position[order[i]] = static_cast<int>(i);
  std::vector<std::vector<int>> factors_at(order.size());
  for (size_t f = 0; f < graph.factors().size(); ++f) {
    int last = 0;
    for (VertexId id : graph.factors()[f].vertices)
      last = std::max(last, position[graph.VertexIndex(id)]);
    factors_at[last].push_back(static_cast<int>(f));
  }
  for (size_t i = 0; i < order.size(); ++i) {
    const Vertex& vertex = graph.vertices()[order[i]];
    if (!IsPoseOfKind(vertex, kind)) {
      return Status::InvalidArgument("vertex " + std::to_string(vertex.id) + " is " +
                                     graph.VariableTypeOf(vertex).name + ", the hierarchy is " +
                                     VertexKindName(kind));
    }
    CAIRN_RETURN_IF_ERROR(AddVertex(vertex.id, vertex.estimate.data(), vertex.fixed));
    for (int f : factors_at[i]) CAIRN_RETURN_IF_ERROR(AddFactor(graph.factors()[f]));
  }
  return Status::Ok();
}

}  // namespace cairn
