#include "cairn/hierarchy/coarse_edge.h"

#include <array>
#include <memory>
#include <string>
#include <unordered_map>

#include "coarse_edge_solver.h"
#include "local_solver.h"

namespace cairn {
namespace {

// Scratch copy of the sub-problem of `vertices`: their poses and the factors among them
// (absolute ones only if `with_absolute`).
struct SubProblem {
  std::vector<std::array<double, kMaxVertexAmbientSize>> poses;
  std::vector<std::unique_ptr<ceres::CostFunction>> costs;
  std::unordered_map<VertexId, int> index;
  internal::LocalProblem problem;
};

Status MakeSubProblem(const PoseGraph& graph, const std::vector<VertexId>& vertices,
                      bool with_absolute, SubProblem* sub) {
  if (vertices.empty()) return Status::InvalidArgument("no vertices");
  const Vertex* first = graph.FindVertex(vertices[0]);
  if (first == nullptr)
    return Status::NotFound("vertex " + std::to_string(vertices[0]) + " is not in the graph");
  CAIRN_RETURN_IF_ERROR(PoseKindOf(*first, "a coarse edge", &sub->problem.kind));
  sub->poses.reserve(vertices.size());
  for (VertexId id : vertices) {
    const Vertex* vertex = graph.FindVertex(id);
    if (vertex == nullptr)
      return Status::NotFound("vertex " + std::to_string(id) + " is not in the graph");
    if (vertex->tag != first->tag) {
      return Status::InvalidArgument(
          "vertex " + std::to_string(id) + " is " + graph.VariableTypeOf(*vertex).name +
          ", vertex " + std::to_string(vertices[0]) + " is " + graph.VariableTypeOf(*first).name);
    }
    if (!sub->index.emplace(id, static_cast<int>(sub->poses.size())).second) {
      return Status::InvalidArgument("vertex " + std::to_string(id) + " is listed twice");
    }
    std::array<double, kMaxVertexAmbientSize> pose;
    pose = vertex->estimate;
    sub->poses.push_back(pose);
  }
  for (auto& pose : sub->poses) sub->problem.poses.push_back(pose.data());
  sub->problem.held.assign(sub->poses.size(), 0);
  for (const Factor& factor : graph.factors()) {
    const FactorType* type = graph.registry().Find(factor.tag);
    if (type == nullptr || (type->is_absolute && !with_absolute)) continue;
    internal::LocalFactor local;
    bool inside = true;
    for (VertexId id : factor.vertices) {
      auto it = sub->index.find(id);
      if (it == sub->index.end()) {
        inside = false;
        break;
      }
      local.variables.push_back(it->second);
    }
    if (!inside) continue;
    sub->costs.push_back(type->make_cost(factor));
    local.cost = sub->costs.back().get();
    sub->problem.factors.push_back(local);
  }
  return Status::Ok();
}

}  // namespace

Status ComputeCoarseEdge(const PoseGraph& graph, const std::vector<VertexId>& vertices,
                         VertexId from, VertexId to, int iterations, Factor* edge) {
  if (from == to)
    return Status::InvalidArgument("a coarse edge needs two vertices, got " + std::to_string(from) +
                                   " twice");
  if (iterations < 0) return Status::InvalidArgument("iterations must be >= 0");
  SubProblem sub;
  CAIRN_RETURN_IF_ERROR(MakeSubProblem(graph, vertices, /*with_absolute=*/false, &sub));
  auto f = sub.index.find(from);
  auto t = sub.index.find(to);
  if (f == sub.index.end() || t == sub.index.end()) {
    return Status::InvalidArgument("from and to must be among the vertices");
  }
  std::unique_ptr<ceres::CostFunction> cost;
  return internal::SolveCoarseEdge(&sub.problem, f->second, t->second, from, to, iterations,
                                   graph.registry(), edge, &cost)
      .WithPrefix("coarse edge " + std::to_string(from) + " -> " + std::to_string(to));
}

Status ComputeCoarsePrior(const PoseGraph& graph, const std::vector<VertexId>& vertices,
                          VertexId representative, int iterations, Factor* prior) {
  if (iterations < 0) return Status::InvalidArgument("iterations must be >= 0");
  SubProblem sub;
  CAIRN_RETURN_IF_ERROR(MakeSubProblem(graph, vertices, /*with_absolute=*/true, &sub));
  auto r = sub.index.find(representative);
  if (r == sub.index.end())
    return Status::InvalidArgument("the representative must be among the vertices");
  std::unique_ptr<ceres::CostFunction> cost;
  return internal::SolveCoarsePrior(&sub.problem, r->second, representative, iterations,
                                    graph.registry(), prior, &cost)
      .WithPrefix("coarse prior on " + std::to_string(representative));
}

}  // namespace cairn
