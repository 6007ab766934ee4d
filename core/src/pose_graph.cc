#include "cairn/core/pose_graph.h"

#include <algorithm>
#include <cctype>
#include <numeric>
#include <string>
#include <utility>

#include <glog/logging.h>

#include "cairn/core/information.h"

namespace cairn {
namespace {

// "an SE2", "an XY", "a beacon": an initialism by its first letter's sound, a word by its
// first letter.
std::string WithArticle(const std::string& name) {
  if (name.empty()) return "a";
  const bool initialism = name.size() > 1 && std::isupper(static_cast<unsigned char>(name[0])) &&
                          (std::isupper(static_cast<unsigned char>(name[1])) ||
                           std::isdigit(static_cast<unsigned char>(name[1])));
  const char first = name[0];
  const bool vowel_sound = initialism ? std::string("AEFHILMNORSX").find(first) != std::string::npos
                                      : std::string("aeiouAEIOU").find(first) != std::string::npos;
  return (vowel_sound ? "an " : "a ") + name;
}

int FindRoot(std::vector<int>* parent, int i) {
  while ((*parent)[i] != i) {
    (*parent)[i] = (*parent)[(*parent)[i]];
    i = (*parent)[i];
  }
  return i;
}

}  // namespace

PoseGraph::PoseGraph(const FactorRegistry* registry) : registry_(registry) {
  CHECK(registry != nullptr) << "PoseGraph needs a FactorRegistry";
}

Status PoseGraph::AddVertex(VertexId id, std::string_view tag, const double* estimate, bool fixed) {
  const VariableType* type = registry_->FindVariable(tag);
  if (type == nullptr) {
    return Status::InvalidArgument("vertex " + std::to_string(id) + ": unknown variable tag '" +
                                   std::string(tag) + "'");
  }
  Vertex vertex;
  vertex.id = id;
  vertex.tag = std::string(tag);
  std::copy(estimate, estimate + type->ambient_size, vertex.estimate.begin());
  vertex.fixed = fixed;
  return AddVertex(std::move(vertex));
}

Status PoseGraph::AddVertex(VertexId id, VertexKind kind, const double* estimate, bool fixed) {
  return AddVertex(id, VertexKindTag(kind), estimate, fixed);
}

Status PoseGraph::AddVertex(Vertex vertex) {
  if (index_of_id_.count(vertex.id) != 0) {
    return Status::InvalidArgument("duplicate vertex id " + std::to_string(vertex.id));
  }
  const VariableType* type = registry_->FindVariable(vertex.tag);
  if (type == nullptr) {
    return Status::InvalidArgument("vertex " + std::to_string(vertex.id) +
                                   ": unknown variable tag '" + vertex.tag + "'");
  }
  CAIRN_RETURN_IF_ERROR(NormalizeEstimate(*type, vertex.estimate.data())
                            .WithPrefix("vertex " + std::to_string(vertex.id)));
  index_of_id_.emplace(vertex.id, static_cast<int>(vertices_.size()));
  vertices_.push_back(std::move(vertex));
  return Status::Ok();
}

Status PoseGraph::AddFactor(Factor factor) {
  CAIRN_RETURN_IF_ERROR(CheckFactor(&factor));
  factors_.push_back(std::move(factor));
  return Status::Ok();
}

Status PoseGraph::CheckFactor(Factor* factor_in) const {
  Factor& factor = *factor_in;
  const FactorType* type = registry_->Find(factor.tag);
  if (type == nullptr) return Status::InvalidArgument("unknown factor tag '" + factor.tag + "'");
  const size_t arity = type->vertex_types.size();
  if (factor.vertices.size() != arity) {
    return Status::InvalidArgument(factor.tag + " connects " + std::to_string(arity) +
                                   " vertices, got " + std::to_string(factor.vertices.size()));
  }
  for (size_t i = 0; i < arity; ++i) {
    const Vertex* vertex = FindVertex(factor.vertices[i]);
    if (vertex == nullptr) {
      return Status::InvalidArgument(factor.tag + " refers to missing vertex " +
                                     std::to_string(factor.vertices[i]));
    }
    if (vertex->tag != type->vertex_types[i]) {
      const VariableType* needed = registry_->FindVariable(type->vertex_types[i]);
      return Status::InvalidArgument(
          factor.tag + " needs " +
          WithArticle(needed != nullptr ? needed->name : type->vertex_types[i]) +
          " vertex, but vertex " + std::to_string(vertex->id) + " is " +
          VariableTypeOf(*vertex).name);
    }
    for (size_t j = 0; j < i; ++j) {
      if (factor.vertices[j] == factor.vertices[i]) {
        return Status::InvalidArgument(factor.tag + " is a self-loop on vertex " +
                                       std::to_string(factor.vertices[i]));
      }
    }
  }
  if (static_cast<int>(factor.measurement.size()) != type->measurement_size) {
    return Status::InvalidArgument(factor.tag + " needs " + std::to_string(type->measurement_size) +
                                   " measurement values, got " +
                                   std::to_string(factor.measurement.size()));
  }
  for (double value : factor.measurement) {
    if (!std::isfinite(value))
      return Status::InvalidArgument(factor.tag + " measurement is not finite");
  }
  if (type->normalize_measurement) {
    CAIRN_RETURN_IF_ERROR(type->normalize_measurement(&factor.measurement).WithPrefix(factor.tag));
  }
  CAIRN_RETURN_IF_ERROR(
      ValidateInformation(factor.information, type->error_size).WithPrefix(factor.tag));
  // Symmetric to the last bit: costs read one triangle, files write the other.
  factor.information = (0.5 * (factor.information + factor.information.transpose())).eval();
  return factor.robust.Validate().WithPrefix(factor.tag);
}

Status PoseGraph::SetRobustKernel(size_t factor_index, const RobustKernel& kernel) {
  if (factor_index >= factors_.size()) {
    return Status::InvalidArgument("no factor " + std::to_string(factor_index) +
                                   " (the graph has " + std::to_string(factors_.size()) + ")");
  }
  CAIRN_RETURN_IF_ERROR(kernel.Validate());
  factors_[factor_index].robust = kernel;
  return Status::Ok();
}

Status PoseGraph::RemoveVertex(VertexId id) {
  const int index = VertexIndex(id);
  if (index < 0) return Status::NotFound("no vertex " + std::to_string(id));
  for (const Factor& factor : factors_) {
    if (std::find(factor.vertices.begin(), factor.vertices.end(), id) != factor.vertices.end()) {
      return Status::FailedPrecondition("vertex " + std::to_string(id) + " is used by a " +
                                        factor.tag + " factor");
    }
  }
  vertices_.erase(vertices_.begin() + index);
  index_of_id_.erase(id);
  for (size_t i = index; i < vertices_.size(); ++i)
    index_of_id_[vertices_[i].id] = static_cast<int>(i);
  return Status::Ok();
}

Status PoseGraph::SetFixed(VertexId id, bool fixed) {
  const int index = VertexIndex(id);
  if (index < 0) return Status::NotFound("no vertex " + std::to_string(id));
  vertices_[index].fixed = fixed;
  return Status::Ok();
}

Status PoseGraph::SetEstimate(VertexId id, const double* estimate) {
  const int index = VertexIndex(id);
  if (index < 0) return Status::NotFound("no vertex " + std::to_string(id));
  Vertex& vertex = vertices_[index];
  const VariableType& type = VariableTypeOf(vertex);
  std::array<double, kMaxVertexAmbientSize> values{};
  std::copy(estimate, estimate + type.ambient_size, values.begin());
  CAIRN_RETURN_IF_ERROR(
      NormalizeEstimate(type, values.data()).WithPrefix("vertex " + std::to_string(id)));
  vertex.estimate = values;
  return Status::Ok();
}

const Vertex* PoseGraph::FindVertex(VertexId id) const {
  const int index = VertexIndex(id);
  return index < 0 ? nullptr : &vertices_[index];
}

const VariableType& PoseGraph::VariableTypeOf(const Vertex& vertex) const {
  const VariableType* type = registry_->FindVariable(vertex.tag);
  CHECK(type != nullptr) << "vertex " << vertex.id << " has the unregistered variable tag '"
                         << vertex.tag << "'";
  return *type;
}

int PoseGraph::VertexIndex(VertexId id) const {
  const auto it = index_of_id_.find(id);
  return it == index_of_id_.end() ? -1 : it->second;
}

std::vector<std::vector<int>> PoseGraph::ConnectedComponents() const {
  const int n = static_cast<int>(vertices_.size());
  std::vector<int> parent(n);
  std::iota(parent.begin(), parent.end(), 0);
  for (const Factor& factor : factors_) {
    const int first = FindRoot(&parent, VertexIndex(factor.vertices[0]));
    for (size_t k = 1; k < factor.vertices.size(); ++k) {
      const int other = FindRoot(&parent, VertexIndex(factor.vertices[k]));
      if (other != first) parent[other] = first;
    }
  }
  // Visit vertices by ascending id so both the components and their members come out sorted.
  std::vector<int> by_id(n);
  std::iota(by_id.begin(), by_id.end(), 0);
  std::sort(by_id.begin(), by_id.end(),
            [this](int a, int b) { return vertices_[a].id < vertices_[b].id; });
  std::vector<int> component_of_root(n, -1);
  std::vector<std::vector<int>> components;
  for (int index : by_id) {
    const int root = FindRoot(&parent, index);
    if (component_of_root[root] < 0) {
      component_of_root[root] = static_cast<int>(components.size());
      components.emplace_back();
    }
    components[component_of_root[root]].push_back(index);
  }
  return components;
}

Status CheckPoseVertices(const PoseGraph& graph, std::string_view who) {
  VertexKind kind;
  for (const Vertex& vertex : graph.vertices())
    CAIRN_RETURN_IF_ERROR(PoseKindOf(vertex, who, &kind));
  return Status::Ok();
}

Status SetLoopClosureRobustKernels(const RobustKernel& kernel, PoseGraph* graph, int* count) {
  CAIRN_RETURN_IF_ERROR(kernel.Validate());
  int set = 0;
  for (size_t i = 0; i < graph->factors().size(); ++i) {
    const Factor& factor = graph->factors()[i];
    if (!IsBinaryFactor(factor) || ClassifyEdge(factor) != EdgeKind::kLoopClosure) continue;
    CAIRN_RETURN_IF_ERROR(graph->SetRobustKernel(i, kernel));
    ++set;
  }
  if (count != nullptr) *count = set;
  return Status::Ok();
}

}  // namespace cairn
