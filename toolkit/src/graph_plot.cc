#include "cairn/toolkit/graph_plot.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>

namespace cairn {
namespace {

// At most this many poses are drawn as dots; beyond it they would only thicken the lines.
constexpr int kMaxPoseDots = 500;

// Vertex indices (into graph.vertices()) in ascending id order.
std::vector<int> IndicesById(const PoseGraph& graph) {
  std::vector<int> order(graph.vertices().size());
  for (size_t i = 0; i < order.size(); ++i) order[i] = static_cast<int>(i);
  std::sort(order.begin(), order.end(),
            [&](int a, int b) { return graph.vertices()[a].id < graph.vertices()[b].id; });
  return order;
}

// One segment per binary factor whose index `wanted` accepts; returns how many were added.
template <typename Wanted>
int AddFactorSegments(const PoseGraph& graph, const Wanted& wanted, PlotLayer* layer) {
  int added = 0;
  for (size_t f = 0; f < graph.factors().size(); ++f) {
    const Factor& factor = graph.factors()[f];
    if (!IsBinaryFactor(factor) || !wanted(f)) continue;
    const Vertex* a = graph.FindVertex(factor.vertices[0]);
    const Vertex* b = graph.FindVertex(factor.vertices[1]);
    if (a == nullptr || b == nullptr) continue;  // PoseGraph guarantees both; be safe anyway
    layer->segments.emplace_back(VertexPosition(*a), VertexPosition(*b));
    ++added;
  }
  return added;
}

// Odometry of `graph` into `layer`, or its trajectory when it has no odometry factor.
void AddOdometryOrTrajectory(const PoseGraph& graph, PlotLayer* layer) {
  if (AddEdgeSegments(graph, EdgeKind::kOdometry, layer) == 0) AddTrajectory(graph, layer);
}

}  // namespace

Eigen::Vector3d VertexPosition(const Vertex& vertex) {
  const double* e = vertex.estimate.data();
  return IsPoseOfKind(vertex, VertexKind::kSE2) ? Eigen::Vector3d(e[0], e[1], 0.0)
                                                : Eigen::Vector3d(e[0], e[1], e[2]);
}

int AddEdgeSegments(const PoseGraph& graph, EdgeKind kind, PlotLayer* layer) {
  return AddFactorSegments(
      graph, [&](size_t f) { return ClassifyEdge(graph.factors()[f]) == kind; }, layer);
}

int AddTrajectory(const PoseGraph& graph, PlotLayer* layer) {
  const std::vector<int> order = IndicesById(graph);
  std::vector<Eigen::Vector3d> run;
  const auto flush = [&] {
    if (run.size() >= 2) layer->polylines.push_back(run);
    run.clear();
  };
  for (size_t k = 0; k < order.size(); ++k) {
    const Vertex& vertex = graph.vertices()[order[k]];
    if (k > 0 && graph.vertices()[order[k - 1]].id != vertex.id - 1) flush();
    run.push_back(VertexPosition(vertex));
  }
  flush();
  return static_cast<int>(order.size());
}

int AddVertexPoints(const PoseGraph& graph, PlotLayer* layer) {
  for (const Vertex& vertex : graph.vertices()) layer->points.push_back(VertexPosition(vertex));
  return static_cast<int>(graph.vertices().size());
}

double SuggestedStrokeWidth(int segments) {
  constexpr double kThick = 1.6;
  constexpr double kThin = 0.45;
  constexpr double kFew = 500.0;
  constexpr double kMany = 20000.0;
  if (segments <= kFew) return kThick;
  if (segments >= kMany) return kThin;
  const double t = std::log(segments / kFew) / std::log(kMany / kFew);
  return kThick + t * (kThin - kThick);
}

Status MakeGraphPlotLayers(const GraphPlotSources& sources, std::vector<PlotLayer>* layers) {
  if (sources.estimate == nullptr) return Status::InvalidArgument("graph plot: no graph given");
  const auto check = [](const PoseGraph* graph, const std::string& label) {
    if (graph != nullptr && graph->vertices().empty()) {
      return Status::InvalidArgument("graph plot: the " + label + " graph has no vertices");
    }
    return graph != nullptr ? CheckPoseVertices(*graph, "a graph plot (" + label + ")")
                            : Status::Ok();
  };
  CAIRN_RETURN_IF_ERROR(check(sources.estimate, sources.estimate_label));
  CAIRN_RETURN_IF_ERROR(check(sources.initial, sources.initial_label));
  CAIRN_RETURN_IF_ERROR(check(sources.ground_truth, sources.ground_truth_label));

  const PoseGraph& estimate = *sources.estimate;
  std::vector<char> rejected(estimate.factors().size(), 0);
  if (sources.rejected_factors != nullptr) {
    for (size_t f : *sources.rejected_factors) {
      if (f >= rejected.size()) {
        return Status::InvalidArgument("graph plot: rejected factor " + std::to_string(f) +
                                       " is not one of the " + sources.estimate_label +
                                       " graph's " + std::to_string(rejected.size()) + " factors");
      }
      rejected[f] = 1;
    }
  }
  const double width = SuggestedStrokeWidth(static_cast<int>(estimate.factors().size()));
  std::vector<PlotLayer> out;

  if (sources.initial != nullptr) {
    PlotLayer initial;
    initial.name = sources.initial_label;
    initial.color = kInitialColor;
    initial.stroke_width = width;
    AddOdometryOrTrajectory(*sources.initial, &initial);
    out.push_back(std::move(initial));
  }
  if (sources.ground_truth != nullptr) {
    PlotLayer truth;
    truth.name = sources.ground_truth_label;
    truth.color = kGroundTruthColor;
    truth.stroke_width = std::max(1.0, width);
    truth.dash = PlotDash::kDashed;
    AddTrajectory(*sources.ground_truth, &truth);
    out.push_back(std::move(truth));
  }

  PlotLayer loops;
  loops.name = sources.estimate_label + ": loop closures";
  loops.color = kLoopClosureColor;
  loops.stroke_width = 0.7 * width;
  loops.opacity = 0.55;  // dense closures stay see-through
  const auto kept_closure = [&](size_t f) {
    return !rejected[f] && ClassifyEdge(estimate.factors()[f]) == EdgeKind::kLoopClosure;
  };
  if (AddFactorSegments(estimate, kept_closure, &loops) > 0) out.push_back(std::move(loops));

  PlotLayer odometry;
  odometry.color = kOdometryColor;
  odometry.stroke_width = width;
  const auto kept_odometry = [&](size_t f) {
    return !rejected[f] && ClassifyEdge(estimate.factors()[f]) == EdgeKind::kOdometry;
  };
  const bool has_odometry = AddFactorSegments(estimate, kept_odometry, &odometry) > 0;
  if (!has_odometry) AddTrajectory(estimate, &odometry);
  odometry.name = sources.estimate_label + (has_odometry ? ": odometry" : ": trajectory");
  out.push_back(std::move(odometry));

  PlotLayer dropped;
  dropped.name = sources.estimate_label + ": rejected";
  dropped.color = kRejectedColor;
  dropped.stroke_width = std::max(1.0, 0.7 * width);
  dropped.dash = PlotDash::kDashed;
  if (AddFactorSegments(
          estimate, [&](size_t f) { return rejected[f] != 0; }, &dropped) > 0) {
    out.push_back(std::move(dropped));
  }

  if (static_cast<int>(estimate.vertices().size()) <= kMaxPoseDots) {
    PlotLayer poses;
    poses.name = sources.estimate_label + ": poses";
    poses.color = kOdometryColor;
    poses.point_radius = 1.5 * width;
    AddVertexPoints(estimate, &poses);
    out.push_back(std::move(poses));
  }
  *layers = std::move(out);
  return Status::Ok();
}

}  // namespace cairn
