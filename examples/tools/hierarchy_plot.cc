#include "hierarchy_plot.h"

#include <algorithm>
#include <memory>
#include <string>

#include "cairn/hierarchy/hierarchy.h"
#include "cairn/toolkit/graph_plot.h"

namespace cairn {
namespace internal {
namespace {

// Level 1, 2, 3, ... (cycled): red, green, purple, amber.
constexpr const char* kLevelColors[] = {"#d62728", "#2ca02c", "#9467bd", "#ff7f0e"};

}  // namespace

Status MakeHierarchyPlotLayers(const PoseGraph& graph, const HierarchyOptions& options,
                               std::vector<PlotLayer>* layers) {
  if (graph.vertices().empty()) return Status::InvalidArgument("the graph has no vertices");
  CAIRN_RETURN_IF_ERROR(CheckPoseVertices(graph, "the hierarchy"));
  VertexKind kind = VertexKind::kSE2;
  (void)PoseKindOfTag(graph.vertices().front().tag, &kind);
  for (const Vertex& vertex : graph.vertices()) {
    if (!IsPoseOfKind(vertex, kind))
      return Status::InvalidArgument("the hierarchy needs vertices of one kind");
  }
  std::unique_ptr<PoseHierarchy> hierarchy;
  CAIRN_RETURN_IF_ERROR(PoseHierarchy::Create(options, kind, &graph.registry(), &hierarchy));
  CAIRN_RETURN_IF_ERROR(hierarchy->Build(graph, nullptr));

  const PoseGraph& level0 = hierarchy->level(0);
  PlotLayer base;
  base.name = "level 0: " + std::to_string(level0.vertices().size()) + " poses";
  base.color = "#9e9e9e";
  const int segments = AddEdgeSegments(level0, EdgeKind::kOdometry, &base) +
                       AddEdgeSegments(level0, EdgeKind::kLoopClosure, &base);
  base.stroke_width = SuggestedStrokeWidth(segments);
  base.opacity = 0.7;
  layers->push_back(std::move(base));
  for (int k = 1; k < hierarchy->num_levels(); ++k) {
    const PoseGraph& coarse = hierarchy->level(k);
    PlotLayer layer;
    layer.name =
        "level " + std::to_string(k) + ": " + std::to_string(coarse.vertices().size()) + " nodes";
    layer.color = kLevelColors[(k - 1) % (sizeof(kLevelColors) / sizeof(kLevelColors[0]))];
    const int edges = AddEdgeSegments(coarse, EdgeKind::kOdometry, &layer) +
                      AddEdgeSegments(coarse, EdgeKind::kLoopClosure, &layer);
    layer.stroke_width = SuggestedStrokeWidth(edges) * (1.0 + 0.6 * k);
    layer.point_radius = 1.2 + 0.8 * k;
    AddVertexPoints(coarse, &layer);
    layers->push_back(std::move(layer));
  }
  return Status::Ok();
}

}  // namespace internal
}  // namespace cairn
