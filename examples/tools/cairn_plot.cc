// cairn_plot: draws a pose graph top-down as SVG: odometry and loop closures in distinct
// colours, optionally over a ground truth and an initial guess, with metre axes and a legend.
//
//   cairn_plot --input=optimized.g2o --initial=intel.g2o --output=intel.svg
//   cairn_plot --input=sphere2500.g2o --view=xz --output=sphere.svg
#include <filesystem>
#include <iostream>
#include <string>

#include <gflags/gflags.h>

#include "cairn/cli/factors.h"
#include "cairn/cli/failure.h"
#include "cairn/cli/output_paths.h"
#include "cairn/cli/startup.h"
#include "cairn/core/graph_io.h"
#include "cairn/toolkit/graph_plot.h"
#include "cairn/toolkit/svg_plot.h"
#include "cairn/toolkit/trajectory.h"
#include "hierarchy_plot.h"

DEFINE_string(
    plugins, "",
    "factor plugins to load before reading the input (comma-separated shared libraries, as "
    "cairn_optimize --plugins), so files with their tags can be read");
DEFINE_string(input, "", "graph to draw (.g2o or .graph), in full colour");
DEFINE_string(groundtruth, "",
              "optional ground truth trajectory: a graph's vertices (.g2o, .graph) or a TUM "
              "trajectory (.tum, .txt)");
DEFINE_string(initial, "", "optional graph drawn muted underneath, e.g. the initial guess");
DEFINE_string(output, "", "where to write the SVG");
DEFINE_string(format, "auto", "format of all input files: auto (from the extension), g2o, toro");
DEFINE_string(view, "xy", "xy (top-down) or xz (side view)");
DEFINE_int32(width, 1000, "image width in pixels");
DEFINE_string(title, "", "title above the plot; default: the input file's name");
DEFINE_int32(
    hierarchy_levels, 0,
    "N >= 2: build the HOG-Man hierarchy of the input (N levels including level 0) and draw each "
    "level in its own colour over level 0 (then --initial/--groundtruth are not drawn); 0: the "
    "plain graph");
DEFINE_bool(skip_unknown_tags, false, "warn once per unknown tag and skip its lines");
DEFINE_bool(repair_information, false,
            "project information matrices that are not positive definite to the nearest "
            "positive-definite matrix instead of rejecting the file");

namespace {

using cairn::cli::Fail;

// Reads `path` into `graph`; an empty file (no vertex) is an error naming the file.
cairn::Status Load(const std::string& path, cairn::PoseGraph* graph) {
  cairn::GraphFormat format;
  CAIRN_RETURN_IF_ERROR(cairn::ParseGraphFormat(FLAGS_format, &format));
  cairn::ReadOptions options;
  options.skip_unknown_tags = FLAGS_skip_unknown_tags;
  options.repair_information = FLAGS_repair_information;
  CAIRN_RETURN_IF_ERROR(cairn::ReadGraph(path, format, options, graph, nullptr));
  if (graph->vertices().empty()) {
    return cairn::Status::InvalidArgument(path + ": no vertices to plot (empty graph)");
  }
  return cairn::Status::Ok();
}

// The ground truth as a graph of vertices: a graph file as Load reads it, or a TUM trajectory
// whose poses become SE3 vertices numbered in file order.
cairn::Status LoadGroundTruth(const std::string& path, cairn::PoseGraph* graph) {
  cairn::TrajectoryFormat format;
  if (!cairn::ResolveTrajectoryFormat(path, cairn::TrajectoryFormat::kAuto, &format).ok() ||
      format != cairn::TrajectoryFormat::kTum) {
    return Load(path, graph);
  }
  cairn::Trajectory trajectory;
  CAIRN_RETURN_IF_ERROR(cairn::ReadTrajectory(path, format, &trajectory));
  for (const cairn::StampedPose& pose : trajectory.poses) {
    double values[7];
    pose.pose.ToArray(values);
    CAIRN_RETURN_IF_ERROR(graph->AddVertex(pose.id, cairn::VertexKind::kSE3, values));
  }
  return cairn::Status::Ok();
}

std::string BaseName(const std::string& path) {
  return std::filesystem::path(path).filename().string();
}

int Main(int argc, char** argv) {
  cairn::cli::Start(
      "draw a pose graph as SVG: cairn_plot --input=FILE [--groundtruth=FILE] [--initial=FILE] "
      "--output=PLOT.svg",
      &argc, &argv, cairn::cli::OpenMp::kAsIs, {"input", "output"});
  cairn::PlotOptions options;
  cairn::Status status = cairn::ParsePlotView(FLAGS_view, &options.view);
  if (!status.ok()) return Fail(status.WithPrefix("--view"));
  options.width = FLAGS_width;
  options.title = FLAGS_title.empty() ? BaseName(FLAGS_input) : FLAGS_title;
  status = options.Validate();
  if (status.ok()) status = cairn::cli::CheckOutputs({{"output", FLAGS_output}});
  if (status.ok()) {
    status = cairn::cli::CheckOutputsAreNotInputs(
        {{"output", FLAGS_output}},
        {{"input", FLAGS_input}, {"initial", FLAGS_initial}, {"groundtruth", FLAGS_groundtruth}});
  }
  if (!status.ok()) return Fail(status);

  cairn::FactorRegistry registry;
  status = cairn::cli::RegisterFactors(FLAGS_plugins, &registry);
  if (!status.ok()) return Fail(status);
  cairn::PoseGraph estimate(&registry);
  status = Load(FLAGS_input, &estimate);
  if (!status.ok()) return Fail(status);

  cairn::GraphPlotSources sources;
  sources.estimate = &estimate;
  sources.estimate_label = BaseName(FLAGS_input);
  cairn::PoseGraph initial(&registry), truth(&registry);
  if (!FLAGS_initial.empty()) {
    cairn::cli::ExitIfError(Load(FLAGS_initial, &initial));
    sources.initial = &initial;
    sources.initial_label = "initial: " + BaseName(FLAGS_initial);
  }
  if (!FLAGS_groundtruth.empty()) {
    cairn::cli::ExitIfError(LoadGroundTruth(FLAGS_groundtruth, &truth));
    sources.ground_truth = &truth;
    sources.ground_truth_label = "ground truth: " + BaseName(FLAGS_groundtruth);
  }

  std::vector<cairn::PlotLayer> layers;
  if (FLAGS_hierarchy_levels != 0) {
    cairn::HierarchyOptions hierarchy;
    hierarchy.levels = FLAGS_hierarchy_levels;
    status = FLAGS_hierarchy_levels >= 2
                 ? hierarchy.Validate()
                 : cairn::Status::InvalidArgument("must be 0 or at least 2");
    if (status.ok())
      status = cairn::internal::MakeHierarchyPlotLayers(estimate, hierarchy, &layers);
    if (!status.ok()) return Fail(status.WithPrefix("--hierarchy_levels"));
  } else {
    status = cairn::MakeGraphPlotLayers(sources, &layers);
  }
  if (status.ok()) status = cairn::WriteSvgPlot(layers, options, FLAGS_output);
  if (!status.ok()) return Fail(status);
  std::cout << "wrote " << FLAGS_output << " (" << estimate.vertices().size() << " vertices, "
            << estimate.factors().size() << " edges, view " << cairn::PlotViewName(options.view)
            << ")\n";
  return 0;
}

}  // namespace

int main(int argc, char** argv) { return cairn::cli::RunGuarded(Main, argc, argv); }
