#ifndef CAIRN_TOOLKIT_GRAPH_PLOT_H_
#define CAIRN_TOOLKIT_GRAPH_PLOT_H_

#include <string>
#include <vector>

#include <Eigen/Core>

#include "cairn/core/factor.h"
#include "cairn/core/pose_graph.h"
#include "cairn/core/status.h"
#include "cairn/core/vertex.h"
#include "cairn/toolkit/svg_plot.h"

namespace cairn {

// Pose graphs as plot layers (svg_plot.h). A vertex is drawn at its translation in world metres
// (SE2: z = 0); a binary factor as the segment between its two vertices. Factors of one vertex
// (absolute priors) or of more than two are not drawn.

// The pose vertex's position in world metres: [x y 0] for SE2, [x y z] for SE3.
Eigen::Vector3d VertexPosition(const Vertex& vertex);

// Appends to `layer` (its style untouched) one segment per binary factor of `kind`. Returns the
// number of segments added.
int AddEdgeSegments(const PoseGraph& graph, EdgeKind kind, PlotLayer* layer);
// Appends to `layer` the trajectory: the vertices in ascending id order joined by polylines,
// broken where an id is skipped. Returns the number of vertices used.
int AddTrajectory(const PoseGraph& graph, PlotLayer* layer);
// Appends to `layer` one point per vertex.
int AddVertexPoints(const PoseGraph& graph, PlotLayer* layer);

// A line width in pixels that keeps a plot of `segments` lines readable: 1.6 px up to 500
// segments, thinning log-linearly to 0.45 px at 20000 and beyond.
double SuggestedStrokeWidth(int segments);

// What the standard graph picture (cairn_plot, cairn_optimize --plot) overlays. Not owned.
struct GraphPlotSources {
  // Required, drawn in full colour: odometry, loop closures (distinct colour, under the
  // odometry), and the poses as dots when there are at most 500.
  const PoseGraph* estimate = nullptr;
  std::string estimate_label = "estimate";  // legend prefix, e.g. "optimized"
  // Optional, muted and under the estimate: the initial guess's odometry (its trajectory if it
  // has no odometry factors), and the ground truth's trajectory.
  const PoseGraph* initial = nullptr;
  std::string initial_label = "initial guess";
  const PoseGraph* ground_truth = nullptr;
  std::string ground_truth_label = "ground truth";
  // Optional: the factors a robust solve rejected, as indices into estimate->factors() (e.g.
  // ConsistentOptimizationSummary::rejected): the binary ones drawn dashed in red over the
  // odometry and left out of the loop closures' and odometry's layers.
  const std::vector<size_t>* rejected_factors = nullptr;
};

// Colours of the standard picture.
inline constexpr const char* kOdometryColor = "#1c4f9c";     // deep blue
inline constexpr const char* kLoopClosureColor = "#e8590c";  // orange
inline constexpr const char* kInitialColor = "#a3a3a3";      // grey
inline constexpr const char* kGroundTruthColor = "#2b8a3e";  // green, dashed
inline constexpr const char* kRejectedColor = "#c92a2a";     // red, dashed

// The standard picture's layers, bottom first: initial guess, ground truth, loop closures,
// odometry, rejected factors, poses. Fails when `estimate` is missing, a given graph has no
// vertex, one has a vertex that is not a pose (a landmark: FailedPrecondition "... needs pose
// vertices ..."), or a rejected index is not one of the estimate's factors.
Status MakeGraphPlotLayers(const GraphPlotSources& sources, std::vector<PlotLayer>* layers);

}  // namespace cairn

#endif  // CAIRN_TOOLKIT_GRAPH_PLOT_H_
