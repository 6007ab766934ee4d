#include "cairn/toolkit/svg_plot.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <tuple>
#include <unordered_set>

#include "cairn/core/atomic_file.h"

namespace cairn {
namespace {

// Layout constants in pixels, relative to PlotOptions::font_size where they hold text.
constexpr double kCharWidthPerFontSize = 0.62;  // a generous average for sans-serif glyphs
constexpr double kLegendSwatchLength = 28.0;
constexpr double kLegendGap = 6.0;         // swatch to label
constexpr double kLegendEntrySpacing = 22.0;
// Pixel coordinates are written in units of 1/kCoordinateScale pixel: 0.1 px, i.e. four or
// five significant digits on a 1000-pixel image.
constexpr double kCoordinateScale = 10.0;
// Geometry is clipped to the plot area grown by this much, so strokes end under the clip path
// and far-off points never turn into huge numbers in the file.
constexpr double kClipSlack = 8.0;

double TitleBlock(const PlotOptions& options) {
  return options.title.empty() ? 0.0 : std::round(1.3 * options.font_size) + 12.0;
}
// From the plot area's bottom edge to the legend's first row: tick labels and the axis label.
double BelowAreaBlock(const PlotOptions& options) { return 2.0 * options.font_size + 24.0; }
double LegendRowHeight(const PlotOptions& options) { return options.font_size + 10.0; }

double TextWidth(const std::string& text, const PlotOptions& options) {
  return kCharWidthPerFontSize * options.font_size * static_cast<double>(text.size());
}

bool IsFinite(const Eigen::Vector2d& p) { return std::isfinite(p.x()) && std::isfinite(p.y()); }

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
    const double width =
        kLegendSwatchLength + kLegendGap + TextWidth(layers[i].name, options);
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

// Clips the segment a-b to the rectangle [lo, hi] (Liang-Barsky). False when nothing is left.
bool ClipSegment(const Eigen::Vector2d& lo, const Eigen::Vector2d& hi, Eigen::Vector2d* a,
                 Eigen::Vector2d* b) {
  const Eigen::Vector2d d = *b - *a;
  double t0 = 0.0;
  double t1 = 1.0;
  const double p[4] = {-d.x(), d.x(), -d.y(), d.y()};
  const double q[4] = {a->x() - lo.x(), hi.x() - a->x(), a->y() - lo.y(), hi.y() - a->y()};
  for (int i = 0; i < 4; ++i) {
    if (p[i] == 0.0) {
      if (q[i] < 0.0) return false;  // parallel to this edge and outside it
      continue;
    }
    const double t = q[i] / p[i];
    if (p[i] < 0.0) {
      t0 = std::max(t0, t);
    } else {
      t1 = std::min(t1, t);
    }
    if (t0 > t1) return false;
  }
  const Eigen::Vector2d start = *a;
  *a = start + t0 * d;
  *b = start + t1 * d;
  return true;
}

// An SVG path's "d" text built from pixel positions quantized to 0.1 px: "M" absolute moves,
// "l" relative lines between quantized positions (exact, so no drift accumulates), and no move
// where a segment starts at the pen's position. Consecutive odometry edges thus become one run,
// and a segment that quantizes onto one already drawn (either direction) is left out: dense
// graphs repeat the same pixel pairs many times.
class PathBuilder {
 public:
  void Segment(const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
    const long long ax = Quantize(a.x());
    const long long ay = Quantize(a.y());
    const long long bx = Quantize(b.x());
    const long long by = Quantize(b.y());
    if (ax == bx && ay == by) return;  // shorter than 0.1 px: invisible
    const bool forward = std::tie(ax, ay) < std::tie(bx, by);
    const SegmentKey key = forward ? SegmentKey{ax, ay, bx, by} : SegmentKey{bx, by, ax, ay};
    if (!drawn_.insert(key).second) return;
    // Continuing from the pen, the previous "l" repeats implicitly (SVG path grammar).
    if (!has_pen_ || pen_x_ != ax || pen_y_ != ay) {
      d_ += 'M';
      AppendNumber(ax);
      AppendNumber(ay);
      d_ += 'l';
    }
    AppendNumber(bx - ax);
    AppendNumber(by - ay);
    has_pen_ = true;
    pen_x_ = bx;
    pen_y_ = by;
  }

  // A dot: a zero-length subpath, which SVG strokes as a circle under round line caps.
  void Dot(const Eigen::Vector2d& p) {
    d_ += 'M';
    AppendNumber(Quantize(p.x()));
    AppendNumber(Quantize(p.y()));
    d_ += "h0";
    has_pen_ = false;
  }

  bool empty() const { return d_.empty(); }
  const std::string& d() const { return d_; }

 private:
  static long long Quantize(double pixels) { return std::llround(pixels * kCoordinateScale); }

  // `units` tenths of a pixel in the shortest form ("12", "1.5", ".5", "-.5"), after a space
  // unless it follows a command letter or starts with '-'.
  void AppendNumber(long long units) {
    char buffer[32];
    const char* sign = units < 0 ? "-" : "";
    const long long magnitude = units < 0 ? -units : units;
    const long long whole = magnitude / 10;
    const long long tenth = magnitude % 10;
    int n = 0;
    if (tenth == 0) {
      n = std::snprintf(buffer, sizeof(buffer), "%s%lld", sign, whole);
    } else if (whole == 0) {
      n = std::snprintf(buffer, sizeof(buffer), "%s.%lld", sign, tenth);
    } else {
      n = std::snprintf(buffer, sizeof(buffer), "%s%lld.%lld", sign, whole, tenth);
    }
    const char last = d_.empty() ? 'M' : d_.back();
    if (last != 'M' && last != 'l' && buffer[0] != '-') d_ += ' ';
    d_.append(buffer, n);
  }

  struct SegmentKey {
    long long ax, ay, bx, by;
    bool operator==(const SegmentKey& other) const {
      return ax == other.ax && ay == other.ay && bx == other.bx && by == other.by;
    }
  };
  struct SegmentKeyHash {
    size_t operator()(const SegmentKey& k) const {
      size_t h = std::hash<long long>()(k.ax);
      for (const long long v : {k.ay, k.bx, k.by}) {
        h ^= std::hash<long long>()(v) + 0x9e3779b97f4a7c15ULL + (h << 6) + (h >> 2);
      }
      return h;
    }
  };

  std::string d_;
  bool has_pen_ = false;
  long long pen_x_ = 0;
  long long pen_y_ = 0;
  std::unordered_set<SegmentKey, SegmentKeyHash> drawn_;
};

std::string EscapeXml(const std::string& text) {
  std::string out;
  out.reserve(text.size());
  for (const char c : text) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      case '\'': out += "&apos;"; break;
      default:
        // Control characters are not allowed in XML 1.0 text; write them as spaces.
        out += (static_cast<unsigned char>(c) < 0x20 && c != '\t' && c != '\n') ? ' ' : c;
    }
  }
  return out;
}

// A pixel quantity for attributes: at most two decimals, trailing zeros dropped.
std::string Px(double value) {
  char buffer[32];
  std::snprintf(buffer, sizeof(buffer), "%.2f", value);
  std::string text(buffer);
  while (!text.empty() && text.back() == '0') text.pop_back();
  if (!text.empty() && text.back() == '.') text.pop_back();
  if (text == "-0") text = "0";
  return text;
}

std::string DashArray(PlotDash dash, double stroke_width) {
  const double unit = std::max(1.0, stroke_width);
  switch (dash) {
    case PlotDash::kSolid: return "";
    case PlotDash::kDashed: return Px(5.0 * unit) + " " + Px(3.5 * unit);
    case PlotDash::kDotted: return Px(1.0 * unit) + " " + Px(2.5 * unit);
  }
  return "";
}

// Round caps and joins: dense runs of short segments read as smooth curves, and zero-length
// subpaths are drawn as dots.
std::string StrokeAttributes(const std::string& color, double stroke_width, double opacity,
                             PlotDash dash) {
  std::string out = " fill=\"none\" stroke=\"" + EscapeXml(color) + "\" stroke-width=\"" +
                    Px(stroke_width) + "\" stroke-linecap=\"round\" stroke-linejoin=\"round\"";
  if (opacity < 1.0) out += " stroke-opacity=\"" + Px(opacity) + "\"";
  const std::string dashes = DashArray(dash, stroke_width);
  if (!dashes.empty()) out += " stroke-dasharray=\"" + dashes + "\"";
  return out;
}

void AppendText(double x, double y, const std::string& anchor, const std::string& text,
                const std::string& extra, std::string* svg) {
  *svg += "<text x=\"" + Px(x) + "\" y=\"" + Px(y) + "\" text-anchor=\"" + anchor + "\"" + extra +
          ">" + EscapeXml(text) + "</text>\n";
}

// One layer's geometry as one <path> (plus one for its points), clipped to the area.
void AppendLayer(const PlotLayer& layer, const PlotFrame& frame, PlotView view,
                 std::string* svg) {
  const Eigen::Vector2d lo(frame.area_left - kClipSlack, frame.area_top - kClipSlack);
  const Eigen::Vector2d hi(frame.area_left + frame.area_width + kClipSlack,
                           frame.area_top + frame.area_height + kClipSlack);
  const auto pixel = [&](const Eigen::Vector3d& world) {
    return frame.ToPixel(ProjectToPlane(world, view));
  };
  PathBuilder lines;
  const auto add_segment = [&](Eigen::Vector2d a, Eigen::Vector2d b) {
    if (!IsFinite(a) || !IsFinite(b)) return;
    if (ClipSegment(lo, hi, &a, &b)) lines.Segment(a, b);
  };
  for (const auto& segment : layer.segments) {
    add_segment(pixel(segment.first), pixel(segment.second));
  }
  for (const auto& polyline : layer.polylines) {
    for (size_t i = 1; i < polyline.size(); ++i) {
      add_segment(pixel(polyline[i - 1]), pixel(polyline[i]));
    }
  }
  // A named layer's paths carry its name as a <title> (a browser shows it on hover).
  const std::string close =
      layer.name.empty() ? "\"/>\n" : "\"><title>" + EscapeXml(layer.name) + "</title></path>\n";
  if (!lines.empty()) {
    *svg += "<path" +
            StrokeAttributes(layer.color, layer.stroke_width, layer.opacity, layer.dash) +
            " d=\"" + lines.d() + close;
  }
  PathBuilder dots;
  for (const Eigen::Vector3d& world : layer.points) {
    const Eigen::Vector2d p = pixel(world);
    if (IsFinite(p) && (p.array() >= lo.array()).all() && (p.array() <= hi.array()).all()) {
      dots.Dot(p);
    }
  }
  if (!dots.empty()) {
    *svg += "<path" +
            StrokeAttributes(layer.color, 2.0 * layer.point_radius, layer.opacity,
                             PlotDash::kSolid) +
            " d=\"" + dots.d() + close;
  }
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
  const double aspect = std::clamp(range.y() / range.x(), options.min_area_aspect,
                                   options.max_area_aspect);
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

Status ParsePlotView(const std::string& name, PlotView* view) {
  if (name == "xy") {
    *view = PlotView::kXY;
  } else if (name == "xz") {
    *view = PlotView::kXZ;
  } else {
    return Status::InvalidArgument("unknown plot view '" + name + "' (xy, xz)");
  }
  return Status::Ok();
}

const char* PlotViewName(PlotView view) { return view == PlotView::kXY ? "xy" : "xz"; }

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

Status RenderSvgPlot(const std::vector<PlotLayer>& layers, const PlotOptions& options,
                     std::string* svg) {
  PlotFrame frame;
  CAIRN_RETURN_IF_ERROR(ComputePlotFrame(layers, options, &frame));
  const double font = options.font_size;
  const double left = frame.area_left;
  const double top = frame.area_top;
  const double right = frame.area_left + frame.area_width;
  const double bottom = frame.area_top + frame.area_height;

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

  out += "<g clip-path=\"url(#cairn-plot-area)\">\n";
  for (const PlotLayer& layer : layers) AppendLayer(layer, frame, options.view, &out);
  out += "</g>\n";
  out += "<rect x=\"" + Px(left) + "\" y=\"" + Px(top) + "\" width=\"" + Px(frame.area_width) +
         "\" height=\"" + Px(frame.area_height) +
         "\" fill=\"none\" stroke=\"#555\" stroke-width=\"1\"/>\n";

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
  out += "</svg>\n";
  *svg = std::move(out);
  return Status::Ok();
}

Status WriteSvgPlot(const std::vector<PlotLayer>& layers, const PlotOptions& options,
                    const std::string& path) {
  std::string svg;
  CAIRN_RETURN_IF_ERROR(RenderSvgPlot(layers, options, &svg));
  return WriteFileAtomically(path, svg);
}

}  // namespace cairn
