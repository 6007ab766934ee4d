#ifndef CAIRN_CORE_POSE_GRAPH_H_
#define CAIRN_CORE_POSE_GRAPH_H_

#include <string_view>
#include <unordered_map>
#include <vector>

#include "cairn/core/factor.h"
#include "cairn/core/factor_registry.h"
#include "cairn/core/status.h"
#include "cairn/core/vertex.h"

namespace cairn {

// Vertices (poses, landmarks, a plugin's variables) and factors (measurements). Grows one vertex
// or factor at a time; every addition is validated, so a graph never holds data Ceres would
// choke on.
class PoseGraph {
 public:
  // `registry` describes the variable and factor tags this graph accepts; not owned, must
  // outlive the graph.
  explicit PoseGraph(const FactorRegistry* registry);

  // Fails on a duplicate id, a variable tag the registry does not know, or an estimate
  // NormalizeEstimate rejects (non-finite, a zero quaternion); the estimate is stored
  // normalized (SE3 quaternions renormalized). Only the first ambient_size entries of
  // `estimate` (of the vertex's type) are read. The VertexKind form adds a pose.
  Status AddVertex(VertexId id, std::string_view tag, const double* estimate, bool fixed = false);
  Status AddVertex(VertexId id, VertexKind kind, const double* estimate, bool fixed = false);
  Status AddVertex(Vertex vertex);

  // Fails on an unknown tag, a wrong number of vertices, a missing vertex or one of the wrong
  // variable type, a vertex used twice (self-loop), a wrong measurement size, non-finite values,
  // or an information matrix that is not symmetric positive definite, or a robust kernel with a
  // width that is not positive and finite.
  Status AddFactor(Factor factor);
  // The checks AddFactor applies, without adding anything: the one validation of a factor, for
  // files, code and candidate edges alike. On success `factor` is as AddFactor would store it
  // (measurement normalized by its type, information symmetric); on failure it may be partly
  // normalized.
  Status CheckFactor(Factor* factor) const;
  // Sets the robust kernel of factors()[factor_index] (the only part of a factor that changes).
  Status SetRobustKernel(size_t factor_index, const RobustKernel& kernel);

  // Removes a vertex no factor uses (FailedPrecondition otherwise; NotFound when absent); the
  // vertices after it move down one index.
  Status RemoveVertex(VertexId id);
  Status SetFixed(VertexId id, bool fixed);
  // Sets the estimate (ambient_size values of the vertex's type), normalized as AddVertex does.
  Status SetEstimate(VertexId id, const double* estimate);

  const Vertex* FindVertex(VertexId id) const;
  // The variable type of a vertex of this graph (every vertex's tag is registered).
  const VariableType& VariableTypeOf(const Vertex& vertex) const;
  // Index of the vertex in vertices(), or -1.
  int VertexIndex(VertexId id) const;
  const std::vector<Vertex>& vertices() const { return vertices_; }
  const std::vector<Factor>& factors() const { return factors_; }
  const FactorRegistry& registry() const { return *registry_; }

  // Connected components through factors of two or more vertices. Each lists vertex indices
  // (into vertices()) in ascending id order; components are ordered by their lowest id.
  std::vector<std::vector<int>> ConnectedComponents() const;

 private:
  const FactorRegistry* registry_;
  std::vector<Vertex> vertices_;
  std::vector<Factor> factors_;
  std::unordered_map<VertexId, int> index_of_id_;
};

// OK when every vertex of `graph` is a pose (VertexKind), else FailedPrecondition naming the
// first other one: "<who> needs pose vertices (...), vertex 7 is VERTEX_XY".
Status CheckPoseVertices(const PoseGraph& graph, std::string_view who);

// Sets `kernel` on every loop closure of `graph` (a binary factor not between consecutive ids,
// see ClassifyEdge), the factors a wrong place recognition corrupts; `*count` (may be null) is
// how many. Odometry and priors keep theirs.
Status SetLoopClosureRobustKernels(const RobustKernel& kernel, PoseGraph* graph, int* count);

}  // namespace cairn

#endif  // CAIRN_CORE_POSE_GRAPH_H_
