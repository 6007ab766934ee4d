#include "cairn/toolkit/svg_plot.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

#include "cairn/core/atomic_file.h"
#include "cairn/core/enum_names.h"
#include "svg_elements.h"

namespace cairn {
namespace {

using internal::AppendLayer;
using internal::AppendText;
using internal::IsFinite;
using internal::Px;
using internal::StrokeAttributes;

// Layout constants in pixels, relative to PlotOptions::font_size where they hold text.
constexpr double kCharWidthPerFontSize = 0.62;  // a generous average for sans-serif glyphs
constexpr double kLegendSwatchLength = 28.0;
constexpr double kLegendGap = 6.0;  // swatch to label
constexpr double kLegendEntrySpacing = 22.0;

double TitleBlock(const PlotOptions& options) {
  return options.title.empty() ? 0.0 : std::round(1.3 * options.font_size) + 12.0;
}
// From the plot area's bottom edge to the legend's first row: tick labels and the axis label.
double BelowAreaBlock(const PlotOptions& options) { return 2.0 * options.font_size + 24.0; }
double LegendRowHeight(const PlotOptions& options) { return options.font_size + 10.0; }

double TextWidth(const std::string& text, const PlotOptions& options) {
  return kCharWidthPerFontSize * options.font_size * static_cast<double>(text.size());
}

// Legend entries: the index of the layer, its row and its x in pixels from the area's left.
struct LegendEntry {
  int layer = 0;
  int row = 0;
  double x = 0.0;
};

std::vector<LegendEntry> LayoutLegend(const std::vector<PlotLayer>& layers,
                                      const PlotOptions& options, double area_width) {
  std::vector<LegendEntry> entries;
  int row = 0;
  double x = 0.0;
  for (size_t i = 0; i < layers.size(); ++i) {
    if (layers[i].name.empty()) continue;
    const double width = kLegendSwatchLength + kLegendGap + TextWidth(layers[i].name, options);
    if (x > 0.0 && x + width > area_width) {
      ++row;
      x = 0.0;
    }
    entries.push_back({static_cast<int>(i), row, x});
    x += width + kLegendEntrySpacing;
  }
  return entries;
}

int LegendRows(const std::vector<LegendEntry>& entries) {
  return entries.empty() ? 0 : entries.back().row + 1;
}

Status ValidateLayer(const PlotLayer& layer, size_t index) {
  const std::string which =
      "plot layer " + std::to_string(index) + (layer.name.empty() ? "" : " '" + layer.name + "'");
  if (layer.color.empty()) return Status::InvalidArgument(which + ": empty color");
  if (!std::isfinite(layer.stroke_width) || layer.stroke_width <= 0.0 ||
      layer.stroke_width > 100.0) {
    return Status::InvalidArgument(which + ": stroke_width must be in (0, 100] pixels");
  }
  if (!std::isfinite(layer.point_radius) || layer.point_radius <= 0.0 ||
      layer.point_radius > 100.0) {
    return Status::InvalidArgument(which + ": point_radius must be in (0, 100] pixels");
  }
  if (!(layer.opacity > 0.0 && layer.opacity <= 1.0)) {
    return Status::InvalidArgument(which + ": opacity must be in (0, 1]");
  }
  return Status::Ok();
}

// Grows [lo, hi] by the finite projected points of `layer`.
void AccumulateBounds(const PlotLayer& layer, PlotView view, Eigen::Vector2d* lo,
                      Eigen::Vector2d* hi) {
  const auto add = [&](const Eigen::Vector3d& world) {
    const Eigen::Vector2d p = ProjectToPlane(world, view);
    if (!IsFinite(p)) return;
    *lo = lo->cwiseMin(p);
    *hi = hi->cwiseMax(p);
  };
  for (const auto& segment : layer.segments) {
    // A segment is drawn only when both ends are finite; so it counts only then.
    if (IsFinite(ProjectToPlane(segment.first, view)) &&
        IsFinite(ProjectToPlane(segment.second, view))) {
      add(segment.first);
      add(segment.second);
    }
  }
  for (const auto& polyline : layer.polylines) {
    for (const Eigen::Vector3d& p : polyline) add(p);
  }
  for (const Eigen::Vector3d& p : layer.points) add(p);
}

// Tick positions in metres: one step on both axes (equal aspect, so the grid cells are
// squares), about one tick per options.pixels_per_tick along the longer side of the area.
struct AxisTicks {
  double step = 1.0;
  std::vector<double> u;  // horizontal axis
  std::vector<double> v;  // vertical axis
};

AxisTicks ComputeTicks(const PlotFrame& frame, const PlotOptions& options) {
  AxisTicks ticks;
  const double range = std::max(frame.world_max.x() - frame.world_min.x(),
                                frame.world_max.y() - frame.world_min.y());
  const double area_pixels = std::max(frame.area_width, frame.area_height);
  ticks.step = NiceTickStep(
      range, std::max(2, static_cast<int>(std::lround(area_pixels / options.pixels_per_tick))));
  const auto fill = [&](double lo, double hi, std::vector<double>* values) {
    // Far from the origin (|coordinate| / step beyond 2^50) multiples of the step are no longer
    // distinct doubles: no ticks rather than wrong ones.
    const double limit = std::ldexp(1.0, 50);
    if (std::abs(lo / ticks.step) > limit || std::abs(hi / ticks.step) > limit) return;
    const long long first = static_cast<long long>(std::ceil(lo / ticks.step - 1e-9));
    const long long last = static_cast<long long>(std::floor(hi / ticks.step + 1e-9));
    for (long long k = first; k <= last && values->size() < 1000; ++k) {
      values->push_back(static_cast<double>(k) * ticks.step);
    }
  };
  fill(frame.world_min.x(), frame.world_max.x(), &ticks.u);
  fill(frame.world_min.y(), frame.world_max.y(), &ticks.v);
  return ticks;
}

// The frame for data bounds [lo, hi] and padded `range` (metres) with the plot area starting
// `area_left` pixels from the image's left edge.
PlotFrame LayoutFrame(const Eigen::Vector2d& lo, const Eigen::Vector2d& hi,
                      const Eigen::Vector2d& range, double area_left,
                      const std::vector<PlotLayer>& layers, const PlotOptions& options) {
  PlotFrame out;
  out.width = options.width;
  out.area_left = area_left;
  out.area_top = options.top_margin + TitleBlock(options);
  out.area_width = options.width - area_left - options.right_margin;
  const double aspect =
      std::clamp(range.y() / range.x(), options.min_area_aspect, options.max_area_aspect);
  out.area_height = std::round(out.area_width * aspect);
  out.pixels_per_metre = std::min(out.area_width / range.x(), out.area_height / range.y());
  const Eigen::Vector2d center = 0.5 * (lo + hi);
  const Eigen::Vector2d half(0.5 * out.area_width / out.pixels_per_metre,
                             0.5 * out.area_height / out.pixels_per_metre);
  out.world_min = center - half;
  out.world_max = center + half;
  const int rows = LegendRows(LayoutLegend(layers, options, out.area_width));
  out.height = std::ceil(out.area_top + out.area_height + BelowAreaBlock(options) +
                         rows * LegendRowHeight(options) + (rows > 0 ? 8.0 : 0.0));
  return out;
}

// x of the vertical axis label's baseline (rotated a quarter turn counter-clockwise, its
// glyphs rise towards -x), and the gap from the plot area to the right end of a tick label.
double VerticalAxisLabelX(const PlotOptions& options) { return options.font_size + 3.0; }
constexpr double kTickLabelGap = 8.0;

}  // namespace

constexpr internal::EnumName<PlotView> kPlotViewNames[] = {{PlotView::kXY, "xy"},
                                                           {PlotView::kXZ, "xz"}};

CAIRN_ENUM_NAME_FUNCTIONS(PlotView, kPlotViewNames, "plot view", ParsePlotView, PlotViewName)

Eigen::Vector2d ProjectToPlane(const Eigen::Vector3d& world, PlotView view) {
  return view == PlotView::kXY ? Eigen::Vector2d(world.x(), world.y())
                               : Eigen::Vector2d(world.x(), world.z());
}

Status PlotOptions::Validate() const {
  if (width < 200 || width > 20000) {
    return Status::InvalidArgument("plot width must be in [200, 20000] pixels, got " +
                                   std::to_string(width));
  }
  if (left_margin < 0 || right_margin < 0 || top_margin < 0) {
    return Status::InvalidArgument("plot margins must be >= 0 pixels");
  }
  if (width - left_margin - right_margin < 100) {
    return Status::InvalidArgument("plot margins leave less than 100 pixels of plot area");
  }
  if (!(padding_fraction >= 0.0 && padding_fraction <= 1.0)) {
    return Status::InvalidArgument("plot padding_fraction must be in [0, 1]");
  }
  if (!(min_area_aspect > 0.0 && min_area_aspect <= max_area_aspect && max_area_aspect <= 10.0)) {
    return Status::InvalidArgument(
        "plot area aspect bounds must satisfy 0 < min_area_aspect <= max_area_aspect <= 10");
  }
  if (font_size < 6 || font_size > 72) {
    return Status::InvalidArgument("plot font_size must be in [6, 72] pixels");
  }
  if (pixels_per_tick < 20 || pixels_per_tick > 2000) {
    return Status::InvalidArgument("plot pixels_per_tick must be in [20, 2000]");
  }
  return Status::Ok();
}

Eigen::Vector2d PlotFrame::ToPixel(const Eigen::Vector2d& plane) const {
  return Eigen::Vector2d(area_left + (plane.x() - world_min.x()) * pixels_per_metre,
                         area_top + area_height - (plane.y() - world_min.y()) * pixels_per_metre);
}

Status ComputePlotFrame(const std::vector<PlotLayer>& layers, const PlotOptions& options,
                        PlotFrame* frame) {
  CAIRN_RETURN_IF_ERROR(options.Validate());
  if (layers.empty()) return Status::InvalidArgument("nothing to plot: no layers");
  const double inf = std::numeric_limits<double>::infinity();
  Eigen::Vector2d lo(inf, inf);
  Eigen::Vector2d hi(-inf, -inf);
  for (size_t i = 0; i < layers.size(); ++i) {
    CAIRN_RETURN_IF_ERROR(ValidateLayer(layers[i], i));
    if (layers[i].include_in_bounds) AccumulateBounds(layers[i], options.view, &lo, &hi);
  }
  if (!(lo.x() <= hi.x() && lo.y() <= hi.y())) {
    return Status::InvalidArgument("nothing to plot: no finite point in the layers");
  }

  // Padded world extent in metres; a single point gets a 1 m window.
  Eigen::Vector2d range = hi - lo;
  double extent = range.maxCoeff();
  if (!(extent > 0.0)) extent = 1.0;
  range.array() += 2.0 * options.padding_fraction * extent;
  range = range.cwiseMax(1e-6 * extent);
  if (!std::isfinite(range.x()) || !std::isfinite(range.y())) {
    return Status::InvalidArgument("nothing to plot: the layers' extent overflows");
  }

  PlotFrame out = LayoutFrame(lo, hi, range, options.left_margin, layers, options);
  // Long vertical tick labels (e.g. UTM northings, "5213400") widen the left margin so they
  // clear the axis label; at most down to a 100-pixel-wide area.
  const AxisTicks ticks = ComputeTicks(out, options);
  double widest = 0.0;
  for (const double v : ticks.v) {
    widest = std::max(widest, TextWidth(FormatTickLabel(v, ticks.step), options));
  }
  const double needed = std::ceil(VerticalAxisLabelX(options) + 6.0 + widest + kTickLabelGap);
  const double most = options.width - options.right_margin - 100.0;
  if (needed > out.area_left && out.area_left < most) {
    out = LayoutFrame(lo, hi, range, std::min(needed, most), layers, options);
  }
  *frame = out;
  return Status::Ok();
}

double NiceTickStep(double range, int target_ticks) {
  const double raw = range / std::max(1, target_ticks);
  const double magnitude = std::pow(10.0, std::floor(std::log10(raw)));
  for (const double multiple : {1.0, 2.0, 5.0}) {
    // The tolerance keeps exact decades (range 100, 10 ticks) at 10 despite rounding.
    if (multiple * magnitude >= raw * (1.0 - 1e-9)) return multiple * magnitude;
  }
  return 10.0 * magnitude;
}

std::string FormatTickLabel(double value, double step) {
  int decimals = 0;
  if (step < 1.0) decimals = std::min(15, static_cast<int>(std::ceil(-std::log10(step) - 1e-9)));
  char buffer[64];
  std::snprintf(buffer, sizeof(buffer), "%.*f", decimals, value);
  std::string text(buffer);
  // "-0", "-0.00": a tick at zero computed as a tiny negative number.
  if (text[0] == '-' && text.find_first_not_of("-0.") == std::string::npos) text.erase(0, 1);
  return text;
}

namespace {

// The grid, the ticks and their labels, and the axis labels.
void AppendAxes(const PlotFrame& frame, const PlotOptions& options, std::string* svg) {
  std::string& out = *svg;
  const double font = options.font_size;
  const double left = frame.area_left;
  const double top = frame.area_top;
  const double right = frame.area_left + frame.area_width;
  const double bottom = frame.area_top + frame.area_height;
  const AxisTicks axis = ComputeTicks(frame, options);
  std::string grid;
  std::string ticks;
  std::string labels;
  for (const double u : axis.u) {
    const double x = frame.ToPixel(Eigen::Vector2d(u, 0.0)).x();
    grid += "M" + Px(x) + " " + Px(top) + "V" + Px(bottom);
    ticks += "M" + Px(x) + " " + Px(bottom) + "v5";
    AppendText(x, bottom + 6.0 + font, "middle", FormatTickLabel(u, axis.step), "", &labels);
  }
  for (const double v : axis.v) {
    const double y = frame.ToPixel(Eigen::Vector2d(0.0, v)).y();
    grid += "M" + Px(left) + " " + Px(y) + "H" + Px(right);
    ticks += "M" + Px(left) + " " + Px(y) + "h-5";
    // 0.35 em below the tick centres the digits on it (no dominant-baseline: not every
    // renderer honours it).
    AppendText(left - kTickLabelGap, y + 0.35 * font, "end", FormatTickLabel(v, axis.step), "",
               &labels);
  }
  if (!grid.empty()) {
    out += "<path fill=\"none\" stroke=\"#e4e4e4\" stroke-width=\"1\" d=\"" + grid + "\"/>\n";
    out += "<path fill=\"none\" stroke=\"#555\" stroke-width=\"1\" d=\"" + ticks + "\"/>\n";
  }
  out += labels;
  AppendText(0.5 * (left + right), bottom + 2.0 * font + 14.0, "middle", "x [m]", "", &out);
  const std::string vertical = options.view == PlotView::kXY ? "y [m]" : "z [m]";
  const double label_x = VerticalAxisLabelX(options);
  out += "<text x=\"" + Px(label_x) + "\" y=\"" + Px(0.5 * (top + bottom)) +
         "\" text-anchor=\"middle\" transform=\"rotate(-90 " + Px(label_x) + " " +
         Px(0.5 * (top + bottom)) + ")\">" + vertical + "</text>\n";
}

// The legend: a swatch and the name of every named layer.
void AppendLegend(const std::vector<PlotLayer>& layers, const PlotFrame& frame,
                  const PlotOptions& options, std::string* svg) {
  std::string& out = *svg;
  const double font = options.font_size;
  const double left = frame.area_left;
  const double bottom = frame.area_top + frame.area_height;
  // Legend, under the axis label, so it never covers data.
  const double legend_top = bottom + BelowAreaBlock(options);
  for (const LegendEntry& entry : LayoutLegend(layers, options, frame.area_width)) {
    const PlotLayer& layer = layers[entry.layer];
    const double x = left + entry.x;
    const double y = legend_top + (entry.row + 0.5) * LegendRowHeight(options);
    const bool dots_only =
        layer.segments.empty() && layer.polylines.empty() && !layer.points.empty();
    // The sample is drawn bolder and more opaque than faint, thin data so that it reads.
    const double opacity = std::max(layer.opacity, 0.85);
    if (dots_only) {
      out += "<path" +
             StrokeAttributes(layer.color, std::max(4.0, 2.0 * layer.point_radius), opacity,
                              PlotDash::kSolid) +
             " d=\"M" + Px(x + 0.5 * kLegendSwatchLength) + " " + Px(y) + "h0\"/>\n";
    } else {
      out += "<path" +
             StrokeAttributes(layer.color, std::max(2.0, layer.stroke_width), opacity, layer.dash) +
             " d=\"M" + Px(x) + " " + Px(y) + "h" + Px(kLegendSwatchLength) + "\"/>\n";
    }
    AppendText(x + kLegendSwatchLength + kLegendGap, y + 0.35 * font, "start", layer.name, "",
               &out);
  }
}

}  // namespace

Status RenderSvgPlot(const std::vector<PlotLayer>& layers, const PlotOptions& options,
                     std::string* svg) {
  PlotFrame frame;
  CAIRN_RETURN_IF_ERROR(ComputePlotFrame(layers, options, &frame));
  const double font = options.font_size;
  const double left = frame.area_left;
  const double top = frame.area_top;
  const double right = frame.area_left + frame.area_width;

  std::string out;
  out += "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" + Px(frame.width) + "\" height=\"" +
         Px(frame.height) + "\" viewBox=\"0 0 " + Px(frame.width) + " " + Px(frame.height) +
         "\" font-family=\"DejaVu Sans, Helvetica, Arial, sans-serif\" font-size=\"" + Px(font) +
         "\" fill=\"#222\">\n";
  out += "<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n";
  out += "<defs><clipPath id=\"cairn-plot-area\"><rect x=\"" + Px(left) + "\" y=\"" + Px(top) +
         "\" width=\"" + Px(frame.area_width) + "\" height=\"" + Px(frame.area_height) +
         "\"/></clipPath></defs>\n";
  if (!options.title.empty()) {
    const double title_size = std::round(1.3 * font);
    AppendText(0.5 * (left + right), options.top_margin + title_size, "middle", options.title,
               " font-size=\"" + Px(title_size) + "\" font-weight=\"bold\"", &out);
  }

  AppendAxes(frame, options, &out);

  out += "<g clip-path=\"url(#cairn-plot-area)\">\n";
  for (const PlotLayer& layer : layers) AppendLayer(layer, frame, options.view, &out);
  out += "</g>\n";
  out += "<rect x=\"" + Px(left) + "\" y=\"" + Px(top) + "\" width=\"" + Px(frame.area_width) +
         "\" height=\"" + Px(frame.area_height) +
         "\" fill=\"none\" stroke=\"#555\" stroke-width=\"1\"/>\n";

  AppendLegend(layers, frame, options, &out);
  out += "</svg>\n";
  *svg = std::move(out);
  return Status::Ok();
}

Status WriteSvgPlot(const std::vector<PlotLayer>& layers, const PlotOptions& options,
                    const std::string& path, AtomicFileSet* outputs) {
  std::string svg;
  CAIRN_RETURN_IF_ERROR(RenderSvgPlot(layers, options, &svg));
  return WriteOrStage(outputs, path, svg);
}

}  // namespace cairn
