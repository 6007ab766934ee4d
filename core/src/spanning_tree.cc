#include "cairn/core/spanning_tree.h"

#include <array>
#include <queue>
#include <vector>

namespace cairn {

Status InitializeFromSpanningTree(PoseGraph* graph) {
  const std::vector<Vertex>& vertices = graph->vertices();
  const std::vector<Factor>& factors = graph->factors();
  const int n = static_cast<int>(vertices.size());
  // Adjacency over binary factors that can predict one end from the other.
  std::vector<std::vector<int>> incident(n);
  for (int f = 0; f < static_cast<int>(factors.size()); ++f) {
    const FactorType* type = graph->registry().Find(factors[f].tag);
    if (factors[f].vertices.size() != 2 || !type->predict_forward || !type->predict_backward) continue;
    incident[graph->VertexIndex(factors[f].vertices[0])].push_back(f);
    incident[graph->VertexIndex(factors[f].vertices[1])].push_back(f);
  }
  std::vector<std::array<double, kMaxVertexAmbientSize>> estimate(n);
  for (int i = 0; i < n; ++i) estimate[i] = vertices[i].estimate;
  std::vector<bool> visited(n, false);
  for (const std::vector<int>& component : graph->ConnectedComponents()) {
    // Roots: every fixed vertex (they keep their poses), else the lowest id.
    std::queue<int> frontier;
    for (int index : component) {
      if (vertices[index].fixed) frontier.push(index);
    }
    if (frontier.empty()) frontier.push(component.front());
    for (std::queue<int> roots = frontier; !roots.empty(); roots.pop()) visited[roots.front()] = true;
    while (!frontier.empty()) {
      const int current = frontier.front();
      frontier.pop();
      for (int f : incident[current]) {
        const Factor& factor = factors[f];
        const FactorType* type = graph->registry().Find(factor.tag);
        const int a = graph->VertexIndex(factor.vertices[0]);
        const int b = graph->VertexIndex(factor.vertices[1]);
        const int next = current == a ? b : a;
        if (visited[next]) continue;
        visited[next] = true;
        if (current == a) {
          type->predict_forward(factor, estimate[a].data(), estimate[b].data());
        } else {
          type->predict_backward(factor, estimate[b].data(), estimate[a].data());
        }
        frontier.push(next);
      }
    }
  }
  for (int i = 0; i < n; ++i) {
    if (vertices[i].fixed) continue;
    CAIRN_RETURN_IF_ERROR(graph->SetEstimate(vertices[i].id, estimate[i].data()));
  }
  return Status::Ok();
}

}  // namespace cairn
