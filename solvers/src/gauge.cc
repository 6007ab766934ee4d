#include "cairn/solvers/gauge.h"

#include <algorithm>
#include <numeric>

#include <glog/logging.h>

namespace cairn {
namespace {

int FindRoot(std::vector<int>* parent, int i) {
  while ((*parent)[i] != i) {
    (*parent)[i] = (*parent)[(*parent)[i]];
    i = (*parent)[i];
  }
  return i;
}

// Components through the links, each by ascending id, ordered by their lowest id.
std::vector<GaugeChoice::Component> ComponentsOf(const GaugeInput& input,
                                                 std::vector<int>* component_of) {
  const int n = static_cast<int>(input.nodes.size());
  std::vector<int> parent(n);
  std::iota(parent.begin(), parent.end(), 0);
  for (const std::vector<int>& link : input.links) {
    if (link.empty()) continue;
    const int first = FindRoot(&parent, link[0]);
    for (size_t k = 1; k < link.size(); ++k) {
      const int other = FindRoot(&parent, link[k]);
      if (other != first) parent[other] = first;
    }
  }
  std::vector<int> by_id(n);
  std::iota(by_id.begin(), by_id.end(), 0);
  std::sort(by_id.begin(), by_id.end(),
            [&input](int a, int b) { return input.nodes[a].id < input.nodes[b].id; });
  std::vector<int> component_of_root(n, -1);
  std::vector<GaugeChoice::Component> components;
  component_of->assign(n, -1);
  for (int node : by_id) {
    const int root = FindRoot(&parent, node);
    if (component_of_root[root] < 0) {
      component_of_root[root] = static_cast<int>(components.size());
      components.emplace_back();
    }
    (*component_of)[node] = component_of_root[root];
    components[component_of_root[root]].nodes.push_back(node);
  }
  return components;
}

}  // namespace

GaugeChoice ChooseGauge(const GaugeInput& input) {
  const int n = static_cast<int>(input.nodes.size());
  for (const std::vector<int>& link : input.links) {
    for (int node : link) CHECK(node >= 0 && node < n) << "gauge input: link to node " << node;
  }
  for (const GaugeInput::AbsoluteFactor& absolute : input.absolutes) {
    CHECK(absolute.node >= 0 && absolute.node < n)
        << "gauge input: absolute on node " << absolute.node;
  }
  GaugeChoice choice;
  std::vector<int> component_of;
  choice.components = ComponentsOf(input, &component_of);
  choice.hold.assign(input.nodes.size(), GaugeHold::kNothing);

  std::vector<std::vector<int>> position_prior_nodes(choice.components.size());
  std::vector<int> position_size(choice.components.size(), 0);  // largest given, per component
  for (const GaugeInput::AbsoluteFactor& absolute : input.absolutes) {
    const int c = component_of[absolute.node];
    if (absolute.position_only) {
      position_prior_nodes[c].push_back(absolute.node);
      position_size[c] = std::max(position_size[c], absolute.position_size);
    } else {
      choice.components[c].anchored = true;
    }
  }
  for (size_t c = 0; c < choice.components.size(); ++c) {
    GaugeChoice::Component& component = choice.components[c];
    std::vector<int>& priors = position_prior_nodes[c];
    std::sort(priors.begin(), priors.end());
    priors.erase(std::unique(priors.begin(), priors.end()), priors.end());
    component.position_prior_vertices = static_cast<int>(priors.size());
    // The gauge vertex: the lowest id holding the gauge (a pose), else the lowest id.
    int gauge = component.nodes.front();
    for (int node : component.nodes) {
      if (input.nodes[node].holds_gauge) {
        gauge = node;
        break;
      }
    }
    const int needed =
        position_size[c] > 0 ? position_size[c] : input.nodes[gauge].position_priors_to_anchor;
    if (component.position_prior_vertices > 0 && component.position_prior_vertices >= needed) {
      component.anchored = true;
    }
    component.root = gauge;
    for (int node : component.nodes) {
      if (!input.nodes[node].fixed) continue;
      if (!component.has_fixed) component.root = node;
      component.has_fixed = true;
      choice.hold[node] = GaugeHold::kWhole;
    }
    if (component.has_fixed || component.anchored) continue;
    choice.hold[gauge] = component.position_prior_vertices > 0 && input.nodes[gauge].is_pose
                             ? GaugeHold::kRotation
                             : GaugeHold::kWhole;
  }
  return choice;
}

GaugeInput GaugeInputOf(const PoseGraph& graph) {
  std::vector<const Factor*> factors;
  factors.reserve(graph.factors().size());
  for (const Factor& factor : graph.factors()) factors.push_back(&factor);
  return GaugeInputOf(graph, factors);
}

GaugeInput GaugeInputOf(const PoseGraph& graph, const std::vector<const Factor*>& factors) {
  GaugeInput input;
  input.nodes.reserve(graph.vertices().size());
  for (const Vertex& vertex : graph.vertices()) {
    GaugeInput::Node node;
    node.id = vertex.id;
    node.fixed = vertex.fixed;
    const VariableType& type = graph.VariableTypeOf(vertex);
    VertexKind kind = VertexKind::kSE2;
    node.is_pose = PoseKindOfTag(vertex.tag, &kind);
    // Another variable's position dimension is unknown here; its priors give theirs.
    node.position_priors_to_anchor =
        node.is_pose ? (kind == VertexKind::kSE2 ? 2 : 3) : type.tangent_size;
    node.holds_gauge = type.holds_gauge;
    input.nodes.push_back(node);
  }
  for (const Factor* pointer : factors) {
    const Factor& factor = *pointer;
    if (factor.vertices.size() >= 2) {
      std::vector<int> link;
      link.reserve(factor.vertices.size());
      for (VertexId id : factor.vertices) link.push_back(graph.VertexIndex(id));
      input.links.push_back(std::move(link));
    }
    const FactorType* type = graph.registry().Find(factor.tag);
    if (type != nullptr && type->is_absolute) {
      input.absolutes.push_back({graph.VertexIndex(factor.vertices[0]), type->position_only,
                                 type->position_only ? type->error_size : 0});
    }
  }
  return input;
}

}  // namespace cairn
