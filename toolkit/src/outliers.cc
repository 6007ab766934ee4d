// PlantOutlierLoopClosures (simulation.h).
#include <cmath>
#include <random>
#include <utility>

#include "cairn/core/pose.h"
#include "cairn/toolkit/simulation.h"

namespace cairn {

Status PlantOutlierLoopClosures(const OutlierOptions& options, PoseGraph* graph,
                                std::vector<size_t>* indices) {
  const std::vector<Vertex>& vertices = graph->vertices();
  if (options.count < 0 || options.count > kMaxSimulatedPoses || !(options.reach > 0.0) ||
      !std::isfinite(options.reach)) {
    return Status::InvalidArgument("outliers need a count in [0, " +
                                   std::to_string(kMaxSimulatedPoses) +
                                   "] and a positive, finite reach");
  }
  if (vertices.size() < 3)
    return Status::FailedPrecondition("outliers need a graph of at least 3 vertices");
  CAIRN_RETURN_IF_ERROR(CheckPoseVertices(*graph, "planting outlier loop closures"));
  VertexKind kind = VertexKind::kSE2;
  (void)PoseKindOfTag(vertices[0].tag, &kind);
  for (const Vertex& vertex : vertices) {
    if (!IsPoseOfKind(vertex, kind))
      return Status::FailedPrecondition("outliers need vertices of one kind");
  }
  const std::string tag = kind == VertexKind::kSE2 ? "EDGE_SE2" : "EDGE_SE3:QUAT";
  std::vector<const Eigen::MatrixXd*> informations;
  for (const Factor& factor : graph->factors()) {
    if (factor.tag == tag) informations.push_back(&factor.information);
  }
  if (informations.empty()) {
    return Status::FailedPrecondition("outliers take their information from " + tag +
                                      " factors; the graph has none");
  }

  std::mt19937 engine(options.seed);
  std::uniform_int_distribution<size_t> pick_vertex(0, vertices.size() - 1);
  std::uniform_int_distribution<size_t> pick_information(0, informations.size() - 1);
  std::uniform_real_distribution<double> offset(-options.reach, options.reach);
  std::uniform_real_distribution<double> heading(-M_PI, M_PI);
  std::normal_distribution<double> normal(0.0, 1.0);
  std::vector<Factor> outliers;
  for (int64_t n = 0; n < options.count; ++n) {
    size_t a = 0, b = 0;
    while ((a > b ? a - b : b - a) < 2) {
      a = pick_vertex(engine);
      b = pick_vertex(engine);
    }
    Factor factor;
    factor.tag = tag;
    factor.vertices = {vertices[std::min(a, b)].id, vertices[std::max(a, b)].id};
    if (kind == VertexKind::kSE2) {
      const double x = offset(engine), y = offset(engine);
      factor.measurement = {x, y, heading(engine)};
    } else {
      const Eigen::Vector3d t(offset(engine), offset(engine), offset(engine));
      Eigen::Vector4d q;  // uniform on SO(3): a normalized 4D Gaussian
      for (int i = 0; i < 4; ++i) q[i] = normal(engine);
      factor.measurement.resize(7);
      SE3(t, Eigen::Quaterniond(q[3], q[0], q[1], q[2]).normalized())
          .ToArray(factor.measurement.data());
    }
    factor.information = *informations[pick_information(engine)];
    outliers.push_back(std::move(factor));
  }
  PoseGraph planted = *graph;
  std::vector<size_t> planted_indices;
  for (Factor& factor : outliers) {
    planted_indices.push_back(planted.factors().size());
    CAIRN_RETURN_IF_ERROR(planted.AddFactor(std::move(factor)));
  }
  *graph = std::move(planted);
  if (indices != nullptr)
    indices->insert(indices->end(), planted_indices.begin(), planted_indices.end());
  return Status::Ok();
}

}  // namespace cairn
