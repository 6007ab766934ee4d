#include "cairn/core/pose_graph.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <string>
#include <utility>

#include <Eigen/Core>
#include <glog/logging.h>

#include "cairn/core/information.h"

namespace cairn {
namespace {

// Checks finiteness and renormalizes SE3 quaternions in place.
Status NormalizeEstimate(VertexKind kind, double* estimate) {
  const int size = AmbientSize(kind);
  for (int i = 0; i < size; ++i) {
    if (!std::isfinite(estimate[i])) return Status::InvalidArgument("vertex estimate is not finite");
  }
  if (kind == VertexKind::kSE3) {
    // stableNorm: no overflow for huge components (a plain sum of squares gives inf).
    const double norm = Eigen::Map<const Eigen::Vector4d>(estimate + 3).stableNorm();
    if (!(norm > 1e-12) || !std::isfinite(norm)) {
      return Status::InvalidArgument("vertex quaternion is zero or not normalizable");
    }
    // Unit to rounding already (e.g. written by cairn): leave the bits alone, so writing and
    // reading back, or optimizing with the vertex held constant, changes nothing.
    if (std::abs(norm - 1.0) > 4 * std::numeric_limits<double>::epsilon()) {
      for (int i = 3; i < 7; ++i) estimate[i] /= norm;
    }
  }
  return Status::Ok();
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

Status PoseGraph::AddVertex(VertexId id, VertexKind kind, const double* estimate, bool fixed) {
  Vertex vertex;
  vertex.id = id;
  vertex.kind = kind;
  std::copy(estimate, estimate + AmbientSize(kind), vertex.estimate.begin());
  vertex.fixed = fixed;
  return AddVertex(std::move(vertex));
}

Status PoseGraph::AddVertex(Vertex vertex) {
  if (index_of_id_.count(vertex.id) != 0) {
    return Status::InvalidArgument("duplicate vertex id " + std::to_string(vertex.id));
  }
  CAIRN_RETURN_IF_ERROR(NormalizeEstimate(vertex.kind, vertex.estimate.data())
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
  const size_t arity = type->vertex_kinds.size();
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
    if (vertex->kind != type->vertex_kinds[i]) {
      return Status::InvalidArgument(factor.tag + " needs an " +
                                     VertexKindName(type->vertex_kinds[i]) + " vertex, but vertex " +
                                     std::to_string(vertex->id) + " is " +
                                     VertexKindName(vertex->kind));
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
    if (!std::isfinite(value)) return Status::InvalidArgument(factor.tag + " measurement is not finite");
  }
  if (type->normalize_measurement) {
    CAIRN_RETURN_IF_ERROR(type->normalize_measurement(&factor.measurement).WithPrefix(factor.tag));
  }
  CAIRN_RETURN_IF_ERROR(ValidateInformation(factor.information, type->error_size).WithPrefix(factor.tag));
  // Symmetric to the last bit: costs read one triangle, files write the other.
  factor.information = (0.5 * (factor.information + factor.information.transpose())).eval();
  return factor.robust.Validate().WithPrefix(factor.tag);
}

Status PoseGraph::SetRobustKernel(size_t factor_index, const RobustKernel& kernel) {
  if (factor_index >= factors_.size()) {
    return Status::InvalidArgument("no factor " + std::to_string(factor_index) + " (the graph has " +
                                   std::to_string(factors_.size()) + ")");
  }
  CAIRN_RETURN_IF_ERROR(kernel.Validate());
  factors_[factor_index].robust = kernel;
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
  std::array<double, kMaxVertexAmbientSize> values{};
  std::copy(estimate, estimate + AmbientSize(vertex.kind), values.begin());
  CAIRN_RETURN_IF_ERROR(NormalizeEstimate(vertex.kind, values.data())
                            .WithPrefix("vertex " + std::to_string(id)));
  vertex.estimate = values;
  return Status::Ok();
}

const Vertex* PoseGraph::FindVertex(VertexId id) const {
  const int index = VertexIndex(id);
  return index < 0 ? nullptr : &vertices_[index];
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
