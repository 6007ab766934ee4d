#include "cairn/hierarchy/hierarchical_solve.h"

#include <chrono>
#include <memory>

#include "cairn/hierarchy/hierarchy.h"
#include "cairn/hierarchy/hierarchy_options.h"

namespace cairn {
namespace internal {

Status SolveHierarchical(const OptimizerOptions& options, bool final_pass, PoseGraph* graph,
                         OptimizerSummary* summary, HierarchicalSolveReport* report) {
  const auto start = std::chrono::steady_clock::now();
  if (graph->vertices().empty()) return Status::InvalidArgument("the graph has no vertices");
  CAIRN_RETURN_IF_ERROR(CheckPoseVertices(*graph, "--solver=hierarchical"));
  VertexKind kind = VertexKind::kSE2;
  (void)PoseKindOfTag(graph->vertices().front().tag, &kind);
  for (const Vertex& vertex : graph->vertices()) {
    if (!IsPoseOfKind(vertex, kind)) {
      return Status::InvalidArgument(
          "--solver=hierarchical needs vertices of one kind; vertex " + std::to_string(vertex.id) +
          " is " + graph->VariableTypeOf(vertex).name + ", others " + VertexKindName(kind));
    }
  }
  *report = HierarchicalSolveReport();
  double initial_chi2 = 0.0;
  CAIRN_RETURN_IF_ERROR(ComputeChi2(*graph, &initial_chi2));
  std::unique_ptr<PoseHierarchy> hierarchy;
  CAIRN_RETURN_IF_ERROR(
      PoseHierarchy::Create(HierarchyOptions(), kind, &graph->registry(), &hierarchy));
  CAIRN_RETURN_IF_ERROR(hierarchy->Build(*graph, nullptr));
  CAIRN_RETURN_IF_ERROR(ComputeChi2(hierarchy->level(0), &report->top_down_chi2));
  report->top_down_kept = !(report->top_down_chi2 > initial_chi2);
  report->levels = std::to_string(hierarchy->num_levels()) + " levels:";
  for (int k = 0; k < hierarchy->num_levels(); ++k) {
    report->levels += (k == 0 ? " " : " / ") + std::to_string(hierarchy->num_nodes(k));
  }
  report->levels += " nodes";
  *summary = OptimizerSummary();
  if (report->top_down_kept) {
    if (final_pass) CAIRN_RETURN_IF_ERROR(hierarchy->OptimizeLevel0(options, summary));
    const PoseGraph& level0 = hierarchy->level(0);
    for (const Vertex& vertex : level0.vertices()) {
      CAIRN_RETURN_IF_ERROR(graph->SetEstimate(vertex.id, vertex.estimate.data()));
    }
  } else if (final_pass) {
    CAIRN_RETURN_IF_ERROR(Optimize(graph, options, summary));
  }
  summary->initial_chi2 = initial_chi2;
  summary->initial_objective = initial_chi2;
  if (!final_pass) {
    summary->vertices = static_cast<int>(graph->vertices().size());
    summary->factors = static_cast<int>(graph->factors().size());
    summary->components = static_cast<int>(graph->ConnectedComponents().size());
    CAIRN_RETURN_IF_ERROR(ComputeChi2(*graph, &summary->final_chi2));
    summary->final_objective = summary->final_chi2;
    summary->termination =
        report->top_down_kept ? "HIERARCHY_TOP_DOWN" : "HIERARCHY_TOP_DOWN_DISCARDED";
  }
  summary->total_seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return Status::Ok();
}

}  // namespace internal
}  // namespace cairn
