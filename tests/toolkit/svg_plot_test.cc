// SVG plots: world-to-pixel mapping (equal aspect, clamped area), tick steps and labels, one
// <path> per layer, the legend, clipping, and errors for empty or invalid input.
#include "cairn/toolkit/svg_plot.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <fstream>
#include <iterator>
#include <limits>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "test_util.h"

namespace cairn {
namespace {

using ::testing::HasSubstr;

PlotLayer PointsLayer(const std::string& name, const std::vector<Eigen::Vector3d>& points) {
  PlotLayer layer;
  layer.name = name;
  layer.points = points;
  return layer;
}

// Options with round numbers: a 1000-pixel-wide plot area starting 100 px from the left.
PlotOptions RoundOptions() {
  PlotOptions options;
  options.width = 1200;
  options.left_margin = 100;
  options.right_margin = 100;
  options.top_margin = 16;
  options.padding_fraction = 0.0;
  return options;
}

size_t Count(const std::string& text, const std::string& needle) {
  size_t count = 0;
  for (size_t at = text.find(needle); at != std::string::npos; at = text.find(needle, at + 1)) {
    ++count;
  }
  return count;
}

// The frame ComputePlotFrame makes with `options` for one layer called `name` of the points `a`
// and `b`; a failure fails the test.
PlotFrame FrameOfTwoPoints(const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                           const PlotOptions& options, const std::string& name = "a") {
  PlotFrame frame;
  const Status status = ComputePlotFrame({PointsLayer(name, {a, b})}, options, &frame);
  EXPECT_TRUE(status.ok()) << status.ToString();
  return frame;
}

// The "d" attribute of the data path titled `name`.
std::string PathData(const std::string& svg, const std::string& name) {
  const size_t title = svg.find("<title>" + name + "</title>");
  if (title == std::string::npos) return "";
  const size_t start = svg.rfind("<path", title);
  const size_t d = svg.find(" d=\"", start);
  if (d == std::string::npos || d > title) return "";
  return svg.substr(d + 4, svg.find('"', d + 4) - (d + 4));
}

TEST(SvgPlotTest, MapsWorldToPixelsWithOneScaleOnBothAxes) {
  // Data 100 m x 50 m into a 1000 px wide area: 10 px per metre, area 500 px high.
  const PlotFrame frame =
      FrameOfTwoPoints(Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(100, 50, 0), RoundOptions());
  EXPECT_DOUBLE_EQ(frame.area_left, 100.0);
  EXPECT_DOUBLE_EQ(frame.area_top, 16.0);
  EXPECT_DOUBLE_EQ(frame.area_width, 1000.0);
  EXPECT_DOUBLE_EQ(frame.area_height, 500.0);
  EXPECT_DOUBLE_EQ(frame.pixels_per_metre, 10.0);
  EXPECT_NEAR(frame.world_min.x(), 0.0, 1e-9);
  EXPECT_NEAR(frame.world_min.y(), 0.0, 1e-9);
  EXPECT_NEAR(frame.world_max.x(), 100.0, 1e-9);
  EXPECT_NEAR(frame.world_max.y(), 50.0, 1e-9);
  // (20 m, 10 m): 200 px right of the area's left edge, 100 px above its bottom (y points down).
  const Eigen::Vector2d pixel = frame.ToPixel(Eigen::Vector2d(20, 10));
  EXPECT_NEAR(pixel.x(), 300.0, 1e-9);
  EXPECT_NEAR(pixel.y(), 16.0 + 500.0 - 100.0, 1e-9);
  // Height: area top + area + tick and axis labels (2 * 13 + 24) + one legend row (13 + 10) + 8.
  EXPECT_DOUBLE_EQ(frame.height, 16.0 + 500.0 + 50.0 + 23.0 + 8.0);
  EXPECT_DOUBLE_EQ(frame.width, 1200.0);
}

TEST(SvgPlotTest, TallDataIsClampedAndCentred) {
  // 10 m x 100 m would want a 10000 px high area; max_area_aspect 1.2 caps it at 1200 px, so
  // the scale is 1200 / 100 = 12 px/m and the data sits in the middle horizontally.
  const PlotFrame frame =
      FrameOfTwoPoints(Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(10, 100, 0), RoundOptions(), "");
  EXPECT_DOUBLE_EQ(frame.area_height, 1200.0);
  EXPECT_DOUBLE_EQ(frame.pixels_per_metre, 12.0);
  const Eigen::Vector2d centre = frame.ToPixel(Eigen::Vector2d(5, 50));
  EXPECT_NEAR(centre.x(), 100.0 + 500.0, 1e-9);
  EXPECT_NEAR(centre.y(), 16.0 + 600.0, 1e-9);
  EXPECT_NEAR(frame.world_max.x() - frame.world_min.x(), 1000.0 / 12.0, 1e-9);
  // No legend entry (unnamed layer): no legend rows.
  EXPECT_DOUBLE_EQ(frame.height, 16.0 + 1200.0 + 50.0);
}

TEST(SvgPlotTest, PaddingAndTitleMoveTheArea) {
  PlotOptions options = RoundOptions();
  options.padding_fraction = 0.1;  // 10 m on each side of a 100 m extent
  options.title = "T";
  const PlotFrame frame =
      FrameOfTwoPoints(Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(100, 100, 0), options);
  // 120 m square into 1000 px; the title adds round(1.3 * 13) + 12 = 29 px above the area.
  EXPECT_DOUBLE_EQ(frame.area_top, 16.0 + 29.0);
  EXPECT_DOUBLE_EQ(frame.area_height, 1000.0);
  EXPECT_NEAR(frame.pixels_per_metre, 1000.0 / 120.0, 1e-12);
  EXPECT_NEAR(frame.world_min.x(), -10.0, 1e-9);
  EXPECT_NEAR(frame.world_max.y(), 110.0, 1e-9);
}

TEST(SvgPlotTest, LongTickLabelsWidenTheLeftMargin) {
  // UTM-like northings: 10 m ticks labelled "5213000" ... (7 digits). They need 13 + 3 (axis
  // label) + 6 + 7 * 0.62 * 13 (digits) + 8 (gap) = 86.4 -> 87 px, more than the default 72.
  const std::vector<PlotLayer> utm = {
      PointsLayer("a", {Eigen::Vector3d(500000, 5213000, 0), Eigen::Vector3d(500100, 5213100, 0)})};
  PlotFrame frame;
  ASSERT_TRUE(ComputePlotFrame(utm, PlotOptions(), &frame).ok());
  EXPECT_DOUBLE_EQ(frame.area_left, 87.0);
  EXPECT_DOUBLE_EQ(frame.area_width, 1000.0 - 87.0 - 24.0);
  std::string svg;
  ASSERT_TRUE(RenderSvgPlot(utm, PlotOptions(), &svg).ok());
  EXPECT_THAT(svg, HasSubstr(">5213050</text>"));
  // Short labels keep the default.
  const std::vector<PlotLayer> local = {
      PointsLayer("a", {Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(100, 100, 0)})};
  ASSERT_TRUE(ComputePlotFrame(local, PlotOptions(), &frame).ok());
  EXPECT_DOUBLE_EQ(frame.area_left, 72.0);
}

TEST(SvgPlotTest, XzViewDrawsZUpwards) {
  EXPECT_EQ(ProjectToPlane(Eigen::Vector3d(1, 2, 3), PlotView::kXY), Eigen::Vector2d(1, 2));
  EXPECT_EQ(ProjectToPlane(Eigen::Vector3d(1, 2, 3), PlotView::kXZ), Eigen::Vector2d(1, 3));
  PlotOptions options = RoundOptions();
  options.view = PlotView::kXZ;
  // y spans 1000 m but does not count in the xz view: the window is 100 m x 50 m.
  const std::vector<PlotLayer> layers = {
      PointsLayer("a", {Eigen::Vector3d(0, -500, 0), Eigen::Vector3d(100, 500, 50)})};
  PlotFrame frame;
  ASSERT_TRUE(ComputePlotFrame(layers, options, &frame).ok());
  EXPECT_DOUBLE_EQ(frame.pixels_per_metre, 10.0);
  std::string svg;
  ASSERT_TRUE(RenderSvgPlot(layers, options, &svg).ok());
  EXPECT_THAT(svg, HasSubstr(">z [m]</text>"));
  EXPECT_THAT(svg, ::testing::Not(HasSubstr(">y [m]</text>")));

  PlotView view;
  ASSERT_TRUE(ParsePlotView("xz", &view).ok());
  EXPECT_EQ(view, PlotView::kXZ);
  EXPECT_STREQ(PlotViewName(view), "xz");
  EXPECT_FALSE(ParsePlotView("yz", &view).ok());
}

TEST(SvgPlotTest, NiceTickStepsFollowOneTwoFive) {
  EXPECT_DOUBLE_EQ(NiceTickStep(100, 10), 10);  // exact decade stays
  EXPECT_DOUBLE_EQ(NiceTickStep(95, 10), 10);
  EXPECT_DOUBLE_EQ(NiceTickStep(101, 10), 20);
  EXPECT_DOUBLE_EQ(NiceTickStep(1000, 5), 200);
  EXPECT_DOUBLE_EQ(NiceTickStep(7, 3), 5);
  EXPECT_DOUBLE_EQ(NiceTickStep(13, 10), 2);
  EXPECT_DOUBLE_EQ(NiceTickStep(3, 10), 0.5);
  EXPECT_NEAR(NiceTickStep(0.03, 3), 0.01, 1e-15);
  EXPECT_DOUBLE_EQ(NiceTickStep(1e6, 4), 5e5);
  EXPECT_DOUBLE_EQ(NiceTickStep(60, 1), 100);

  // Any range: a 1-2-5 step, at most target steps, and the next smaller nice step too many.
  std::mt19937 rng(7);
  for (int trial = 0; trial < 500; ++trial) {
    const double range = std::pow(10.0, testing::Uniform(&rng, -4.0, 6.0));
    const int target = 2 + static_cast<int>(testing::Uniform(&rng, 0.0, 20.0));
    const double step = NiceTickStep(range, target);
    const double mantissa = step / std::pow(10.0, std::floor(std::log10(step) + 1e-12));
    EXPECT_TRUE(std::abs(mantissa - 1) < 1e-9 || std::abs(mantissa - 2) < 1e-9 ||
                std::abs(mantissa - 5) < 1e-9)
        << "range " << range << " step " << step;
    EXPECT_LE(range / step, target * (1 + 1e-9)) << "range " << range;
    // The nice step below: 1 -> 0.5, 2 -> 1, 5 -> 2 (times the same power of ten).
    const double smaller = std::abs(mantissa - 5) < 1e-9 ? 0.4 * step : 0.5 * step;
    EXPECT_GT(range / smaller, target * (1 - 1e-9)) << "range " << range << " step " << step;
  }
}

TEST(SvgPlotTest, TickLabelsHaveTheDecimalsTheStepNeeds) {
  EXPECT_EQ(FormatTickLabel(-20, 10), "-20");
  EXPECT_EQ(FormatTickLabel(150, 50), "150");
  EXPECT_EQ(FormatTickLabel(2.5, 0.5), "2.5");
  EXPECT_EQ(FormatTickLabel(3.0, 0.5), "3.0");
  EXPECT_EQ(FormatTickLabel(0.002, 0.001), "0.002");
  EXPECT_EQ(FormatTickLabel(0.04, 0.02), "0.04");
  EXPECT_EQ(FormatTickLabel(-1e-12, 0.5), "0.0");  // never "-0.0"
  EXPECT_EQ(FormatTickLabel(-1e-12, 5), "0");
}

TEST(SvgPlotTest, EachLayerIsOnePathAndTheLegendListsNamedLayers) {
  PlotLayer dense;
  dense.name = "dense & <edges>";
  dense.color = "#123456";
  for (int i = 0; i < 1000; ++i) {
    dense.segments.emplace_back(Eigen::Vector3d(i, 0, 0), Eigen::Vector3d(i, 10 + i % 7, 0));
  }
  PlotLayer unnamed;
  unnamed.color = "#654321";
  unnamed.polylines.push_back({Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(500, 20, 0)});
  PlotLayer dots = PointsLayer("poses", {Eigen::Vector3d(3, 4, 0)});
  dots.color = "#abcdef";
  PlotOptions options;
  options.title = "my \"plot\"";
  std::string svg;
  ASSERT_TRUE(RenderSvgPlot({dense, unnamed, dots}, options, &svg).ok());

  EXPECT_EQ(svg.rfind("<svg xmlns=\"http://www.w3.org/2000/svg\"", 0), 0u);
  EXPECT_EQ(svg.substr(svg.size() - 7), "</svg>\n");
  EXPECT_EQ(Count(svg, "<svg"), 1u);
  EXPECT_EQ(Count(svg, "<text"), Count(svg, "</text>"));
  EXPECT_EQ(Count(svg, "<g"), Count(svg, "</g>"));
  // Every path element is closed: self-closing, or with just a <title> inside. (Scanned by hand:
  // std::regex recurses per character and overflows the stack on a large SVG under ASan.)
  size_t closed_paths = 0;
  for (size_t at = svg.find("<path"); at != std::string::npos; at = svg.find("<path", at + 1)) {
    const size_t end = svg.find('>', at);
    ASSERT_NE(end, std::string::npos);
    if (svg[end - 1] == '/') {
      ++closed_paths;
      continue;
    }
    const size_t title_end = svg.find("</title></path>", end);
    if (svg.compare(end + 1, 7, "<title>") == 0 && title_end != std::string::npos &&
        svg.find('<', end + 8) == title_end) {
      ++closed_paths;
    }
  }
  EXPECT_EQ(closed_paths, Count(svg, "<path"));
  EXPECT_THAT(svg, HasSubstr(">dense &amp; &lt;edges&gt;</text>"));
  EXPECT_THAT(svg, HasSubstr(">poses</text>"));
  EXPECT_THAT(svg, HasSubstr(">my &quot;plot&quot;</text>"));
  EXPECT_THAT(svg, HasSubstr(">x [m]</text>"));
  EXPECT_THAT(svg, HasSubstr(">y [m]</text>"));
  // 1000 segments: one data path plus the legend's sample line.
  EXPECT_EQ(Count(svg, "stroke=\"#123456\""), 2u);
  // The unnamed layer is drawn, but has no legend sample.
  EXPECT_EQ(Count(svg, "stroke=\"#654321\""), 1u);
  EXPECT_EQ(Count(svg, "stroke=\"#abcdef\""), 2u);
  EXPECT_FALSE(PathData(svg, "dense &amp; &lt;edges&gt;").empty());
  EXPECT_THAT(PathData(svg, "poses"), HasSubstr("h0"));
}

TEST(SvgPlotTest, ChainsSegmentsAndDropsPixelDuplicates) {
  PlotLayer chain;
  chain.name = "chain";
  chain.segments = {{Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(1, 0, 0)},
                    {Eigen::Vector3d(1, 0, 0), Eigen::Vector3d(2, 1, 0)},
                    {Eigen::Vector3d(2, 1, 0), Eigen::Vector3d(1, 0, 0)},  // same line reversed
                    {Eigen::Vector3d(2, 1, 0), Eigen::Vector3d(3, 0, 0)}};
  std::string svg;
  ASSERT_TRUE(RenderSvgPlot({chain}, PlotOptions(), &svg).ok());
  const std::string d = PathData(svg, "chain");
  ASSERT_FALSE(d.empty());
  // One move, then relative lines: 3 distinct segments in one run.
  EXPECT_EQ(Count(d, "M"), 1u) << d;
  EXPECT_EQ(Count(d, "l"), 1u) << d;
}

TEST(SvgPlotTest, NonFinitePointsAreSkipped) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  PlotLayer layer;
  layer.name = "mixed";
  layer.segments = {{Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(100, 50, 0)},
                    {Eigen::Vector3d(nan, 0, 0), Eigen::Vector3d(1e3, 1e3, 0)}};
  layer.points = {Eigen::Vector3d(0, std::numeric_limits<double>::infinity(), 0)};
  PlotFrame frame;
  ASSERT_TRUE(ComputePlotFrame({layer}, RoundOptions(), &frame).ok());
  // The bounds are those of the finite segment (the other one is not drawn, so its finite end
  // does not count either).
  EXPECT_NEAR(frame.world_max.x(), 100.0, 1e-9);
  EXPECT_DOUBLE_EQ(frame.pixels_per_metre, 10.0);
  std::string svg;
  ASSERT_TRUE(RenderSvgPlot({layer}, RoundOptions(), &svg).ok());
  EXPECT_THAT(svg, ::testing::Not(HasSubstr("nan")));
  EXPECT_THAT(svg, ::testing::Not(HasSubstr("inf")));
}

TEST(SvgPlotTest, GeometryOutsideTheBoundsIsClipped) {
  PlotLayer data = PointsLayer("data", {Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(10, 10, 0)});
  PlotLayer far;
  far.name = "far";
  far.include_in_bounds = false;
  far.segments = {{Eigen::Vector3d(5, 5, 0), Eigen::Vector3d(1e12, 5, 0)},  // cut at the edge
                  {Eigen::Vector3d(-1e12, -1e12, 0), Eigen::Vector3d(-1e11, 0, 0)}};  // gone
  far.points = {Eigen::Vector3d(1e9, 0, 0)};
  PlotFrame frame;
  ASSERT_TRUE(ComputePlotFrame({data, far}, PlotOptions(), &frame).ok());
  EXPECT_LT(frame.world_max.x(), 20.0);  // the far layer did not widen the window
  std::string svg;
  ASSERT_TRUE(RenderSvgPlot({data, far}, PlotOptions(), &svg).ok());
  const std::string d = PathData(svg, "far");
  ASSERT_FALSE(d.empty());
  EXPECT_EQ(Count(d, "M"), 1u) << d;  // only the first segment survives
  int digits_in_a_row = 0, longest = 0;
  for (char c : svg) {
    digits_in_a_row = std::isdigit(static_cast<unsigned char>(c)) ? digits_in_a_row + 1 : 0;
    longest = std::max(longest, digits_in_a_row);
  }
  EXPECT_LT(longest, 6) << "a huge number was written";
}

TEST(SvgPlotTest, EmptyOrInvalidInputIsAnError) {
  PlotFrame frame;
  std::string svg;
  Status status = RenderSvgPlot({}, PlotOptions(), &svg);
  EXPECT_EQ(status.code(), Status::Code::kInvalidArgument);
  EXPECT_THAT(status.message(), HasSubstr("no layers"));

  const double nan = std::numeric_limits<double>::quiet_NaN();
  status =
      ComputePlotFrame({PointsLayer("x", {Eigen::Vector3d(nan, 0, 0)})}, PlotOptions(), &frame);
  EXPECT_EQ(status.code(), Status::Code::kInvalidArgument);
  EXPECT_THAT(status.message(), HasSubstr("no finite point"));
  status = ComputePlotFrame({PointsLayer("empty", {})}, PlotOptions(), &frame);
  EXPECT_THAT(status.message(), HasSubstr("no finite point"));

  PlotLayer excluded = PointsLayer("excluded", {Eigen::Vector3d(1, 2, 0)});
  excluded.include_in_bounds = false;
  EXPECT_FALSE(ComputePlotFrame({excluded}, PlotOptions(), &frame).ok());

  PlotLayer bad = PointsLayer("bad", {Eigen::Vector3d(1, 2, 0)});
  bad.stroke_width = 0.0;
  status = ComputePlotFrame({bad}, PlotOptions(), &frame);
  EXPECT_THAT(status.message(), HasSubstr("'bad': stroke_width"));
  bad.stroke_width = 1.0;
  bad.opacity = 0.0;
  EXPECT_THAT(ComputePlotFrame({bad}, PlotOptions(), &frame).message(), HasSubstr("opacity"));
  bad.opacity = 1.0;
  bad.color = "";
  EXPECT_THAT(ComputePlotFrame({bad}, PlotOptions(), &frame).message(), HasSubstr("color"));

  PlotOptions options;
  options.width = 100;
  EXPECT_THAT(options.Validate().message(), HasSubstr("width"));
  options = PlotOptions();
  options.left_margin = 600;
  options.right_margin = 350;
  EXPECT_THAT(options.Validate().message(), HasSubstr("margins"));
  options = PlotOptions();
  options.min_area_aspect = 2.0;
  EXPECT_FALSE(options.Validate().ok());
  EXPECT_TRUE(PlotOptions().Validate().ok());
}

TEST(SvgPlotTest, WritesThroughATemporaryFile) {
  testing::ScratchDir dir;
  const std::vector<PlotLayer> layers = {PointsLayer("a", {Eigen::Vector3d(1, 2, 0)})};
  ASSERT_TRUE(WriteSvgPlot(layers, PlotOptions(), dir.File("plot.svg")).ok());
  EXPECT_THAT(dir.List(), ::testing::ElementsAre("plot.svg"));
  std::ifstream in(dir.File("plot.svg"));
  std::ostringstream content;
  content << in.rdbuf();
  std::string expected;
  ASSERT_TRUE(RenderSvgPlot(layers, PlotOptions(), &expected).ok());
  EXPECT_EQ(content.str(), expected);

  const Status status = WriteSvgPlot(layers, PlotOptions(), dir.File("missing/plot.svg"));
  EXPECT_EQ(status.code(), Status::Code::kIoError);
  EXPECT_THAT(status.message(), HasSubstr("missing/plot.svg"));
  // Nothing to plot: no file is created.
  EXPECT_FALSE(WriteSvgPlot({}, PlotOptions(), dir.File("none.svg")).ok());
  EXPECT_THAT(dir.List(), ::testing::ElementsAre("plot.svg"));
}

}  // namespace
}  // namespace cairn
