#include "cairn/core/spanning_tree.h"

#include <array>
#include <queue>
#include <vector>

namespace cairn {
namespace {

using Estimate = std::array<double, kMaxVertexAmbientSize>;

// Whether `factor` predicts its vertex 1 from vertex 0 (`forward`) or back, and the prediction.
bool CanPredict(const PoseGraph& graph, const Factor& factor, bool forward) {
  const FactorType& type = *graph.registry().Find(factor.tag);
  if (factor.vertices.size() != 2) return false;
  if (forward ? static_cast<bool>(type.predict_forward) : static_cast<bool>(type.predict_backward))
    return true;
  if (!type.relative_pose) return false;
  const VariableType* variable = graph.registry().FindVariable(type.vertex_types[0]);
  return variable != nullptr && variable->compose && variable->inverse;
}

void Predict(const PoseGraph& graph, const Factor& factor, bool forward, const double* from,
             double* to) {
  const FactorType& type = *graph.registry().Find(factor.tag);
  if (forward && type.predict_forward) return type.predict_forward(factor, from, to);
  if (!forward && type.predict_backward) return type.predict_backward(factor, from, to);
  const VariableType& variable = *graph.registry().FindVariable(type.vertex_types[0]);
  if (forward) return variable.compose(from, factor.measurement.data(), to);
  Estimate inverse{};
  variable.inverse(factor.measurement.data(), inverse.data());
  variable.compose(from, inverse.data(), to);
}

}  // namespace

Status InitializeFromSpanningTree(PoseGraph* graph) {
  const std::vector<Vertex>& vertices = graph->vertices();
  const std::vector<Factor>& factors = graph->factors();
  const int n = static_cast<int>(vertices.size());
  // Adjacency: factor f is listed at a vertex it can predict the other end from.
  std::vector<std::vector<int>> incident(n);
  for (int f = 0; f < static_cast<int>(factors.size()); ++f) {
    if (CanPredict(*graph, factors[f], /*forward=*/true)) {
      incident[graph->VertexIndex(factors[f].vertices[0])].push_back(f);
    }
    if (CanPredict(*graph, factors[f], /*forward=*/false)) {
      incident[graph->VertexIndex(factors[f].vertices[1])].push_back(f);
    }
  }
  std::vector<Estimate> estimate(n);
  for (int i = 0; i < n; ++i) estimate[i] = vertices[i].estimate;
  std::vector<bool> visited(n, false);
  for (const std::vector<int>& component : graph->ConnectedComponents()) {
    // Roots: every fixed vertex (they keep their poses), else the lowest id holding the gauge
    // (a pose: a point predicts nothing), else the lowest id.
    std::queue<int> frontier;
    for (int index : component) {
      if (vertices[index].fixed) frontier.push(index);
    }
    for (int index : component) {
      if (!frontier.empty()) break;
      if (graph->VariableTypeOf(vertices[index]).holds_gauge) frontier.push(index);
    }
    if (frontier.empty()) frontier.push(component.front());
    for (std::queue<int> roots = frontier; !roots.empty(); roots.pop())
      visited[roots.front()] = true;
    while (!frontier.empty()) {
      const int current = frontier.front();
      frontier.pop();
      for (int f : incident[current]) {
        const Factor& factor = factors[f];
        const int a = graph->VertexIndex(factor.vertices[0]);
        const int b = graph->VertexIndex(factor.vertices[1]);
        const int next = current == a ? b : a;
        if (visited[next]) continue;
        visited[next] = true;
        Predict(*graph, factor, /*forward=*/current == a, estimate[current].data(),
                estimate[next].data());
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
