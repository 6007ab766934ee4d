#ifndef CAIRN_TOOLKIT_SVG_PLOT_H_
#define CAIRN_TOOLKIT_SVG_PLOT_H_

#include <string>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "cairn/core/atomic_file.h"
#include "cairn/core/status.h"

namespace cairn {

// A small SVG line-plot writer for maps: layers of segments, polylines and points given in world
// metres, drawn top-down with an equal aspect ratio, metre axes, a grid and a legend. No
// dependency beyond the standard library: the SVG text is written here. Each layer becomes one
// <path> element (two if it also has points), so graphs with tens of thousands of edges still
// give a file a browser opens quickly.
//
// Pixel coordinates have their origin at the image's top-left corner, x to the right, y down;
// world coordinates are metres, the plot's vertical world axis points up.

// Which two world coordinates are drawn: x right and y up (top-down), or x right and z up.
enum class PlotView { kXY, kXZ };

// Parses "xy", "xz".
Status ParsePlotView(const std::string& name, PlotView* view);
const char* PlotViewName(PlotView view);  // inverse of ParsePlotView

// (x, y) or (x, z) of a world point in metres.
Eigen::Vector2d ProjectToPlane(const Eigen::Vector3d& world, PlotView view);

enum class PlotDash { kSolid, kDashed, kDotted };

// One legend entry's worth of geometry, drawn in one style. Layers are drawn in order, the first
// at the bottom.
struct PlotLayer {
  std::string name;               // legend label; empty: drawn but not listed in the legend
  std::string color = "#1f77b4";  // an SVG color: "#rrggbb", "rgb(...)" or a color keyword
  double stroke_width = 1.0;      // pixels, for segments and polylines
  PlotDash dash = PlotDash::kSolid;
  double opacity = 1.0;       // in (0, 1]
  double point_radius = 1.5;  // pixels, for points
  // When false the layer is drawn but does not widen the automatic bounds (e.g. a far-off
  // initial guess that would otherwise shrink the result to a speck).
  bool include_in_bounds = true;

  // World metres. Non-finite coordinates are skipped: a segment with one is not drawn, a
  // polyline is broken at one.
  std::vector<std::pair<Eigen::Vector3d, Eigen::Vector3d>> segments;
  std::vector<std::vector<Eigen::Vector3d>> polylines;
  std::vector<Eigen::Vector3d> points;
};

// Image layout. All sizes in pixels. The image's height follows from the data (equal aspect
// ratio), within [min_area_aspect, max_area_aspect] times the plot area's width.
struct PlotOptions {
  PlotView view = PlotView::kXY;
  std::string title;  // drawn above the plot area; empty: none
  int width = 1000;   // the whole image, [200, 20000]
  // Image edge to plot area: room for the vertical axis label and tick labels; widened when
  // the tick labels need more (long coordinates), as far as a 100-pixel plot area allows.
  int left_margin = 72;
  int right_margin = 24;
  int top_margin = 16;  // above the plot area, plus 28 for a title
  // Empty world space kept around the data, as a fraction of the data's larger extent, on
  // each side.
  double padding_fraction = 0.04;
  double min_area_aspect = 0.3;  // plot area height / width
  double max_area_aspect = 1.2;
  int font_size = 13;  // tick labels and legend; the title is 1.3 times this
  // About this many pixels between ticks (steps are 1, 2 or 5 times a power of ten).
  int pixels_per_tick = 80;

  // OK, or which field is out of range.
  Status Validate() const;
};

// Where the world lands in the image, computed from the layers' bounds and the options.
struct PlotFrame {
  double width = 0.0;  // image, pixels
  double height = 0.0;
  // The plot area (the axes' box), pixels.
  double area_left = 0.0;
  double area_top = 0.0;
  double area_width = 0.0;
  double area_height = 0.0;
  // The world window shown in the area, metres of the projected plane (u = x; v = y or z).
  Eigen::Vector2d world_min = Eigen::Vector2d::Zero();
  Eigen::Vector2d world_max = Eigen::Vector2d::Zero();
  double pixels_per_metre = 1.0;  // the same on both axes

  // Pixel position of a projected world point (metres).
  Eigen::Vector2d ToPixel(const Eigen::Vector2d& plane) const;
};

// The frame the layers would be drawn in. Fails on invalid options, no layers, a layer with an
// invalid style, or no finite point in any layer that counts for the bounds.
Status ComputePlotFrame(const std::vector<PlotLayer>& layers, const PlotOptions& options,
                        PlotFrame* frame);

// The tick step for an axis spanning `range` metres with about `target_ticks` ticks: the
// smallest 1, 2 or 5 times a power of ten that gives at most `target_ticks` steps. range > 0,
// target_ticks >= 1.
double NiceTickStep(double range, int target_ticks);

// `value` written with the number of decimals a tick `step` needs ("0.5", "-20", "0.002"),
// never "-0".
std::string FormatTickLabel(double value, double step);

// The whole SVG document; fails as ComputePlotFrame does.
Status RenderSvgPlot(const std::vector<PlotLayer>& layers, const PlotOptions& options,
                     std::string* svg);
// RenderSvgPlot written to `path` through a temporary file renamed into place.
// With `outputs`, staged there instead (published by its Commit, cairn/core/atomic_file.h).
Status WriteSvgPlot(const std::vector<PlotLayer>& layers, const PlotOptions& options,
                    const std::string& path, AtomicFileSet* outputs = nullptr);

}  // namespace cairn

#endif  // CAIRN_TOOLKIT_SVG_PLOT_H_
