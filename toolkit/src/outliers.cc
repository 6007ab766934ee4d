// PlantOutlierLoopClosures (simulation.h).
#include <algorithm>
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
  if (!(options.min_group >= 1 && options.min_group <= options.max_group &&
        options.max_group <= 100)) {
    return Status::InvalidArgument("outlier groups need 1 <= min_group <= max_group <= 100");
  }
  if (vertices.size() < 3)
    return Status::FailedPrecondition("outliers need a graph of at least 3 vertices");
  // Two places of a group's size, apart by more than it.
  if (static_cast<int64_t>(vertices.size()) < 3 * static_cast<int64_t>(options.max_group) + 1) {
    return Status::FailedPrecondition("outlier groups of " + std::to_string(options.max_group) +
                                      " need a graph of at least " +
                                      std::to_string(3 * options.max_group + 1) + " vertices");
  }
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
  std::uniform_int_distribution<int> pick_group(options.min_group, options.max_group);
  // The wrong measurement of a closure from vertex a to b: W, moved along the estimates for
  // the k-th closure of a group (a and b are then the group's first poses).
  const auto measurement = [&](size_t a, size_t b, int k, const std::vector<double>& w) {
    const double* xa = vertices[a].estimate.data();
    const double* xb = vertices[b].estimate.data();
    const double* xak = vertices[a + k].estimate.data();
    const double* xbk = vertices[b + k].estimate.data();
    std::vector<double> z(w.size());
    if (kind == VertexKind::kSE2) {
      (SE2::FromArray(xak).Between(SE2::FromArray(xa)) * SE2::FromArray(w.data()) *
       SE2::FromArray(xb).Between(SE2::FromArray(xbk)))
          .ToArray(z.data());
    } else {
      (SE3::FromArray(xak).Between(SE3::FromArray(xa)) * SE3::FromArray(w.data()) *
       SE3::FromArray(xb).Between(SE3::FromArray(xbk)))
          .ToArray(z.data());
    }
    return z;
  };
  std::vector<Factor> outliers;
  while (static_cast<int64_t>(outliers.size()) < options.count) {
    const int64_t left = options.count - static_cast<int64_t>(outliers.size());
    // Drawn only for groups: independent closures keep the draws they always had.
    const int size =
        options.min_group == options.max_group ? options.min_group : pick_group(engine);
    const int group = static_cast<int>(std::min<int64_t>(size, left));
    // Two places whose group's poses exist and stay apart: a closure between consecutive or
    // equal poses would not be a loop closure.
    size_t a = 0, b = 0;
    while ((a > b ? a - b : b - a) < static_cast<size_t>(group) + 1 ||
           std::max(a, b) + group > vertices.size()) {
      a = pick_vertex(engine);
      b = pick_vertex(engine);
    }
    if (a > b) std::swap(a, b);
    std::vector<double> w;
    if (kind == VertexKind::kSE2) {
      const double x = offset(engine), y = offset(engine);
      w = {x, y, heading(engine)};
    } else {
      const Eigen::Vector3d t(offset(engine), offset(engine), offset(engine));
      Eigen::Vector4d q;  // uniform on SO(3): a normalized 4D Gaussian
      for (int i = 0; i < 4; ++i) q[i] = normal(engine);
      w.resize(7);
      SE3(t, Eigen::Quaterniond(q[3], q[0], q[1], q[2]).normalized()).ToArray(w.data());
    }
    const Eigen::MatrixXd& information = *informations[pick_information(engine)];
    for (int k = 0; k < group; ++k) {
      Factor factor;
      factor.tag = tag;
      factor.vertices = {vertices[a + k].id, vertices[b + k].id};
      factor.measurement = group == 1 ? w : measurement(a, b, k, w);
      factor.information = information;
      outliers.push_back(std::move(factor));
    }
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
