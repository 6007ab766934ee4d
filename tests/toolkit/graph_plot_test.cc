// Pose graphs as plot layers: odometry vs loop closures, trajectories, SE2/SE3 positions, the
// standard picture's overlays and its errors.
#include "cairn/toolkit/graph_plot.h"

#include <cstdint>
#include <string>
#include <vector>

#include "builtin_test_util.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"

namespace cairn {
namespace {

using ::testing::HasSubstr;

// A unit square driven 0 -> 1 -> 2 -> 3, closed by 3 -> 0, plus the diagonal 0 -> 2.
constexpr char kSquare[] =
    "VERTEX_SE2 0 0 0 0\n"
    "VERTEX_SE2 1 1 0 1.5708\n"
    "VERTEX_SE2 2 1 1 3.1416\n"
    "VERTEX_SE2 3 0 1 -1.5708\n"
    "EDGE_SE2 0 1 1 0 1.5708 1 0 0 1 0 1\n"
    "EDGE_SE2 1 2 1 0 1.5708 1 0 0 1 0 1\n"
    "EDGE_SE2 3 0 1 0 1.5708 1 0 0 1 0 1\n"
    "EDGE_SE2 2 3 1 0 1.5708 1 0 0 1 0 1\n"
    "EDGE_SE2 0 2 1 1 3.1416 1 0 0 1 0 1\n";

const PlotLayer* FindLayer(const std::vector<PlotLayer>& layers, const std::string& name) {
  for (const PlotLayer& layer : layers) {
    if (layer.name == name) return &layer;
  }
  return nullptr;
}

TEST(GraphPlotTest, OdometryAndLoopClosuresLandInDifferentLayers) {
  PoseGraph graph = testing::GraphFromText(kSquare);
  GraphPlotSources sources;
  sources.estimate = &graph;
  sources.estimate_label = "est";
  std::vector<PlotLayer> layers;
  ASSERT_TRUE(MakeGraphPlotLayers(sources, &layers).ok());
  // Bottom first: loop closures, odometry, poses (4 vertices: small enough for dots).
  ASSERT_EQ(layers.size(), 3u);
  EXPECT_EQ(layers[0].name, "est: loop closures");
  EXPECT_EQ(layers[1].name, "est: odometry");
  EXPECT_EQ(layers[2].name, "est: poses");
  EXPECT_EQ(layers[0].color, kLoopClosureColor);
  EXPECT_EQ(layers[1].color, kOdometryColor);
  EXPECT_NE(layers[0].color, layers[1].color);

  // Loop closures 3 -> 0 and 0 -> 2, in file order, at the vertices' translations.
  ASSERT_EQ(layers[0].segments.size(), 2u);
  EXPECT_EQ(layers[0].segments[0].first, Eigen::Vector3d(0, 1, 0));
  EXPECT_EQ(layers[0].segments[0].second, Eigen::Vector3d(0, 0, 0));
  EXPECT_EQ(layers[0].segments[1].first, Eigen::Vector3d(0, 0, 0));
  EXPECT_EQ(layers[0].segments[1].second, Eigen::Vector3d(1, 1, 0));
  // Odometry 0 -> 1, 1 -> 2, 2 -> 3.
  ASSERT_EQ(layers[1].segments.size(), 3u);
  EXPECT_EQ(layers[1].segments[2].first, Eigen::Vector3d(1, 1, 0));
  EXPECT_EQ(layers[1].segments[2].second, Eigen::Vector3d(0, 1, 0));
  EXPECT_TRUE(layers[1].polylines.empty());
  EXPECT_EQ(layers[2].points.size(), 4u);

  std::string svg;
  ASSERT_TRUE(RenderSvgPlot(layers, PlotOptions(), &svg).ok());
  EXPECT_EQ(svg.rfind("<svg", 0), 0u);
  EXPECT_EQ(svg.substr(svg.size() - 7), "</svg>\n");
  EXPECT_THAT(svg, HasSubstr(">est: loop closures</text>"));
  EXPECT_THAT(svg, HasSubstr(">est: odometry</text>"));
}

TEST(GraphPlotTest, RejectedFactorsAreDrawnApartFromTheKeptLoopClosures) {
  PoseGraph graph = testing::GraphFromText(kSquare);
  const std::vector<size_t> rejected = {4};  // the diagonal 0 -> 2
  GraphPlotSources sources;
  sources.estimate = &graph;
  sources.estimate_label = "est";
  sources.rejected_factors = &rejected;
  std::vector<PlotLayer> layers;
  ASSERT_TRUE(MakeGraphPlotLayers(sources, &layers).ok());
  const PlotLayer* loops = FindLayer(layers, "est: loop closures");
  const PlotLayer* dropped = FindLayer(layers, "est: rejected");
  ASSERT_NE(loops, nullptr);
  ASSERT_NE(dropped, nullptr);
  ASSERT_EQ(loops->segments.size(), 1u);  // 3 -> 0 kept
  EXPECT_EQ(loops->segments[0].first, Eigen::Vector3d(0, 1, 0));
  ASSERT_EQ(dropped->segments.size(), 1u);
  EXPECT_EQ(dropped->segments[0].first, Eigen::Vector3d(0, 0, 0));
  EXPECT_EQ(dropped->segments[0].second, Eigen::Vector3d(1, 1, 0));
  EXPECT_EQ(dropped->color, kRejectedColor);
  EXPECT_EQ(dropped->dash, PlotDash::kDashed);
  // Above the odometry, under the poses.
  EXPECT_EQ(layers[layers.size() - 2].name, "est: rejected");
  EXPECT_EQ(layers.back().name, "est: poses");
  // Nothing rejected: no layer.
  const std::vector<size_t> none;
  sources.rejected_factors = &none;
  ASSERT_TRUE(MakeGraphPlotLayers(sources, &layers).ok());
  EXPECT_EQ(FindLayer(layers, "est: rejected"), nullptr);
  loops = FindLayer(layers, "est: loop closures");
  ASSERT_NE(loops, nullptr);
  EXPECT_EQ(loops->segments.size(), 2u);
  // An index beyond the factors is an error naming it.
  const std::vector<size_t> beyond = {5};
  sources.rejected_factors = &beyond;
  const Status status = MakeGraphPlotLayers(sources, &layers);
  EXPECT_EQ(status.code(), Status::Code::kInvalidArgument);
  EXPECT_THAT(status.message(), HasSubstr("rejected factor 5"));
}

TEST(GraphPlotTest, Se3VerticesUseTheirTranslation) {
  const PoseGraph graph = testing::GraphFromText(
      "VERTEX_SE3:QUAT 0 1 2 3 0 0 0 1\n"
      "VERTEX_SE3:QUAT 1 4 5 6 0 0 0.6 0.8\n"
      "EDGE_SE3:QUAT 0 1 3 3 3 0 0 0.6 0.8 "
      "1 0 0 0 0 0 1 0 0 0 0 1 0 0 0 1 0 0 1 0 1\n");
  ASSERT_EQ(graph.vertices().size(), 2u);
  EXPECT_EQ(VertexPosition(graph.vertices()[1]), Eigen::Vector3d(4, 5, 6));
  PlotLayer odometry;
  EXPECT_EQ(AddEdgeSegments(graph, EdgeKind::kOdometry, &odometry), 1);
  EXPECT_EQ(AddEdgeSegments(graph, EdgeKind::kLoopClosure, &odometry), 0);
  ASSERT_EQ(odometry.segments.size(), 1u);
  EXPECT_EQ(odometry.segments[0].first, Eigen::Vector3d(1, 2, 3));

  // The side view spans x 1..4 and z 3..6 (3 m square), not y.
  PlotOptions options;
  options.view = PlotView::kXZ;
  options.padding_fraction = 0.0;
  PlotFrame frame;
  ASSERT_TRUE(ComputePlotFrame({odometry}, options, &frame).ok());
  EXPECT_NEAR(frame.world_min.y(), 3.0, 1e-9);
  EXPECT_NEAR(frame.world_max.y(), 6.0, 1e-9);

  Vertex se2;
  se2.tag = kVertexSE2Tag;
  se2.estimate = {7, 8, 0.5};
  EXPECT_EQ(VertexPosition(se2), Eigen::Vector3d(7, 8, 0));
}

TEST(GraphPlotTest, TrajectoryBreaksWhereIdsSkip) {
  PoseGraph graph = testing::GraphFromText(
      "VERTEX_SE2 6 6 0 0\n"
      "VERTEX_SE2 0 0 0 0\n"
      "VERTEX_SE2 2 2 0 0\n"
      "VERTEX_SE2 1 1 0 0\n"
      "VERTEX_SE2 5 5 0 0\n"
      "VERTEX_SE2 9 9 0 0\n");
  PlotLayer layer;
  EXPECT_EQ(AddTrajectory(graph, &layer), 6);
  // 0-1-2 and 5-6; 9 alone is no line.
  ASSERT_EQ(layer.polylines.size(), 2u);
  ASSERT_EQ(layer.polylines[0].size(), 3u);
  EXPECT_EQ(layer.polylines[0][1], Eigen::Vector3d(1, 0, 0));
  EXPECT_EQ(layer.polylines[0][2], Eigen::Vector3d(2, 0, 0));
  ASSERT_EQ(layer.polylines[1].size(), 2u);
  EXPECT_EQ(layer.polylines[1][0], Eigen::Vector3d(5, 0, 0));

  // A graph without odometry factors is drawn as its trajectory.
  GraphPlotSources sources;
  sources.estimate = &graph;
  std::vector<PlotLayer> layers;
  ASSERT_TRUE(MakeGraphPlotLayers(sources, &layers).ok());
  const PlotLayer* trajectory = FindLayer(layers, "estimate: trajectory");
  ASSERT_NE(trajectory, nullptr);
  EXPECT_EQ(trajectory->polylines.size(), 2u);
  EXPECT_EQ(FindLayer(layers, "estimate: loop closures"), nullptr);  // none: no empty layer
}

TEST(GraphPlotTest, InitialGuessAndGroundTruthAreMutedAndUnderneath) {
  PoseGraph estimate = testing::GraphFromText(kSquare);
  PoseGraph initial = testing::GraphFromText(kSquare);
  PoseGraph truth = testing::GraphFromText("VERTEX_SE2 0 0 0 0\nVERTEX_SE2 1 1 0 0\n");
  GraphPlotSources sources;
  sources.estimate = &estimate;
  sources.estimate_label = "optimized";
  sources.initial = &initial;
  sources.ground_truth = &truth;
  std::vector<PlotLayer> layers;
  ASSERT_TRUE(MakeGraphPlotLayers(sources, &layers).ok());
  ASSERT_GE(layers.size(), 4u);
  EXPECT_EQ(layers[0].name, "initial guess");
  EXPECT_EQ(layers[0].color, kInitialColor);
  // The initial guess shows its odometry only, not its loop closures.
  EXPECT_EQ(layers[0].segments.size(), 3u);
  EXPECT_EQ(layers[1].name, "ground truth");
  EXPECT_EQ(layers[1].color, kGroundTruthColor);
  EXPECT_EQ(layers[1].dash, PlotDash::kDashed);
  ASSERT_EQ(layers[1].polylines.size(), 1u);
  EXPECT_EQ(layers[2].name, "optimized: loop closures");
  EXPECT_EQ(layers[3].name, "optimized: odometry");

  std::string svg;
  ASSERT_TRUE(RenderSvgPlot(layers, PlotOptions(), &svg).ok());
  for (const char* label : {"initial guess", "ground truth", "optimized: loop closures",
                            "optimized: odometry", "optimized: poses"}) {
    EXPECT_THAT(svg, HasSubstr(std::string(">") + label + "</text>"));
  }
  // Drawn in order: the grey initial guess before (under) the blue odometry.
  EXPECT_LT(svg.find("stroke=\"" + std::string(kInitialColor) + "\""),
            svg.find("stroke=\"" + std::string(kOdometryColor) + "\""));
}

TEST(GraphPlotTest, MissingOrEmptyGraphsAreErrors) {
  std::vector<PlotLayer> layers;
  GraphPlotSources sources;
  EXPECT_FALSE(MakeGraphPlotLayers(sources, &layers).ok());
  PoseGraph empty(&testing::BuiltinRegistry());
  sources.estimate = &empty;
  Status status = MakeGraphPlotLayers(sources, &layers);
  EXPECT_EQ(status.code(), Status::Code::kInvalidArgument);
  EXPECT_THAT(status.message(), HasSubstr("estimate graph has no vertices"));

  PoseGraph square = testing::GraphFromText(kSquare);
  sources.estimate = &square;
  sources.ground_truth = &empty;
  status = MakeGraphPlotLayers(sources, &layers);
  EXPECT_THAT(status.message(), HasSubstr("ground truth graph has no vertices"));
}

TEST(GraphPlotTest, LandmarkGraphsAreRefused) {
  PoseGraph graph = testing::GraphFromText(std::string(kSquare) +
                                           "VERTEX_XY 9 0.5 0.5\nEDGE_SE2_XY 0 9 0.5 0.5 1 0 1\n");
  GraphPlotSources sources;
  sources.estimate = &graph;
  std::vector<PlotLayer> layers;
  const Status status = MakeGraphPlotLayers(sources, &layers);
  EXPECT_EQ(status.code(), Status::Code::kFailedPrecondition);
  EXPECT_THAT(status.message(),
              HasSubstr("a graph plot (estimate) needs pose vertices (VERTEX_SE2, "
                        "VERTEX_SE3:QUAT), vertex 9 is VERTEX_XY"));
  EXPECT_TRUE(layers.empty());
}

TEST(GraphPlotTest, DenseGraphsGetThinnerLines) {
  EXPECT_DOUBLE_EQ(SuggestedStrokeWidth(0), 1.6);
  EXPECT_DOUBLE_EQ(SuggestedStrokeWidth(500), 1.6);
  EXPECT_DOUBLE_EQ(SuggestedStrokeWidth(20000), 0.45);
  EXPECT_DOUBLE_EQ(SuggestedStrokeWidth(1000000), 0.45);
  double previous = SuggestedStrokeWidth(500);
  for (int segments = 600; segments <= 20000; segments += 700) {
    const double width = SuggestedStrokeWidth(segments);
    EXPECT_LT(width, previous) << segments;
    previous = width;
  }
}

// city10000 (10000 poses, 20687 edges): a compact file with a handful of path elements.
TEST(GraphPlotTest, City10000GivesACompactFile) {
  PoseGraph graph(&testing::BuiltinRegistry());
  CAIRN_READ_DATASET_OR_SKIP("city10000.g2o", &graph);
  GraphPlotSources sources;
  sources.estimate = &graph;
  std::vector<PlotLayer> layers;
  ASSERT_TRUE(MakeGraphPlotLayers(sources, &layers).ok());
  std::string svg;
  ASSERT_TRUE(RenderSvgPlot(layers, PlotOptions(), &svg).ok());
  EXPECT_LT(svg.size(), 1000000u);
  size_t paths = 0;
  for (size_t at = svg.find("<path"); at != std::string::npos; at = svg.find("<path", at + 1)) {
    ++paths;
  }
  EXPECT_LE(paths, 10u);  // grid, ticks, 2 data layers, 2 legend samples
}

}  // namespace
}  // namespace cairn
