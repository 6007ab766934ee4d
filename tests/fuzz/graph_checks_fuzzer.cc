// libFuzzer target: the input is a whole g2o file; an accepted graph then goes through the
// checks the tools run on it: every factor's vertices exist (no dangling id), every information
// matrix is valid, the connected components partition the vertices, the gauge rule holds one
// node per free component, the pose trajectory of ids within 2^53 is valid, and the graph
// structure behind cairn_analyze (weights, T-optimality, tree-connectivity) is computed.
#include <cstddef>
#include <cstdint>
#include <sstream>
#include <string>
#include <vector>

#include "cairn/analysis/edge_weights.h"
#include "cairn/analysis/tree_connectivity.h"
#include "cairn/analysis/weighted_laplacian.h"
#include "cairn/core/information.h"
#include "cairn/solvers/gauge.h"
#include "cairn/toolkit/trajectory.h"
#include "fuzz_graph_input.h"

namespace {

using cairn::fuzz::Die;

void CheckGraph(const cairn::PoseGraph& graph) {
  for (const cairn::Factor& factor : graph.factors()) {
    for (const cairn::VertexId id : factor.vertices) {
      if (graph.FindVertex(id) == nullptr) Die("a factor names an absent vertex", factor.tag);
    }
    const cairn::Status information =
        cairn::ValidateInformation(factor.information, static_cast<int>(factor.information.rows()));
    if (!information.ok())
      Die("an accepted factor has invalid information", information.ToString());
  }
  std::vector<int> seen(graph.vertices().size(), 0);
  for (const std::vector<int>& component : graph.ConnectedComponents()) {
    for (const int index : component) {
      if (index < 0 || index >= static_cast<int>(seen.size()) || seen[index]++ > 0)
        Die("the components do not partition the vertices", std::to_string(index));
    }
  }
  for (const int count : seen) {
    if (count != 1) Die("a vertex is in no component", "");
  }
  const cairn::GaugeChoice gauge = cairn::ChooseGauge(cairn::GaugeInputOf(graph));
  for (const auto& component : gauge.components) {
    if (component.nodes.empty()) Die("the gauge has an empty component", "");
  }

  const cairn::Trajectory trajectory = cairn::TrajectoryFromGraph(graph);
  bool exact = !trajectory.poses.empty();
  for (const cairn::StampedPose& pose : trajectory.poses)
    exact = exact && cairn::IsExactTimestampId(pose.id);
  if (exact) {
    const cairn::Status status = cairn::CheckTrajectory(trajectory);
    if (!status.ok()) Die("a graph's trajectory fails CheckTrajectory", status.ToString());
  }

  cairn::GraphStructure structure;
  if (!cairn::BuildGraphStructure(graph, cairn::WeightRule::kGeometricMean, &structure).ok())
    return;  // not a pose graph of one kind: refused with a Status
  const cairn::Status valid = cairn::ValidateGraphStructure(structure);
  if (!valid.ok()) Die("BuildGraphStructure made an invalid structure", valid.ToString());
  double t_optimality = 0.0;
  (void)cairn::ComputeTOptimality(structure, &t_optimality);
  cairn::TreeConnectivity connectivity;
  (void)cairn::ComputeTreeConnectivity(structure, &connectivity);
}

void ReadAndCheck(const std::string& bytes, const cairn::ReadOptions& options) {
  cairn::PoseGraph graph(&cairn::fuzz::BuiltinRegistry());
  std::istringstream in(bytes);
  if (!cairn::ReadGraphFromStream(in, "fuzz.g2o", cairn::GraphFormat::kG2o, options, &graph,
                                  nullptr)
           .ok())
    return;
  CheckGraph(graph);
}

}  // namespace

extern "C" int LLVMFuzzerInitialize(int* /*argc*/, char*** /*argv*/) {
  cairn::fuzz::QuietLogging();
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string bytes(reinterpret_cast<const char*>(data), size);
  ReadAndCheck(bytes, cairn::ReadOptions());
  cairn::ReadOptions lenient;
  lenient.skip_unknown_tags = true;
  lenient.repair_information = true;
  ReadAndCheck(bytes, lenient);
  return 0;
}
