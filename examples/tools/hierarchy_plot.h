#ifndef CAIRN_EXAMPLES_TOOLS_HIERARCHY_PLOT_H_
#define CAIRN_EXAMPLES_TOOLS_HIERARCHY_PLOT_H_

#include <vector>

#include "cairn/core/pose_graph.h"
#include "cairn/core/status.h"
#include "cairn/hierarchy/hierarchy_options.h"
#include "cairn/toolkit/svg_plot.h"

namespace cairn {
namespace internal {

// cairn_plot --hierarchy_levels=N: builds the HOG-Man hierarchy of `graph` as it is
// (PoseHierarchy::Build with `options`: top level optimized, corrections propagated; the
// estimates drawn are the hierarchy's) and appends one layer per level, level 0 at the bottom
// (its edges muted), then each coarse level k's edges and nodes over it in its own colour,
// thicker the higher the level. `graph`'s vertices must all be of one kind.
Status MakeHierarchyPlotLayers(const PoseGraph& graph, const HierarchyOptions& options,
                               std::vector<PlotLayer>* layers);

}  // namespace internal
}  // namespace cairn

#endif  // CAIRN_EXAMPLES_TOOLS_HIERARCHY_PLOT_H_
