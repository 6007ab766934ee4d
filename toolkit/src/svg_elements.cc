#include "svg_elements.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <tuple>
#include <unordered_set>

namespace cairn {
namespace internal {
namespace {

// Pixel coordinates are written in units of 1/kCoordinateScale pixel: 0.1 px, i.e. four or
// five significant digits on a 1000-pixel image.
constexpr double kCoordinateScale = 10.0;
// Geometry is clipped to the plot area grown by this much, so strokes end under the clip path
// and far-off points never turn into huge numbers in the file.
constexpr double kClipSlack = 8.0;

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

std::string DashArray(PlotDash dash, double stroke_width) {
  const double unit = std::max(1.0, stroke_width);
  switch (dash) {
    case PlotDash::kSolid:
      return "";
    case PlotDash::kDashed:
      return Px(5.0 * unit) + " " + Px(3.5 * unit);
    case PlotDash::kDotted:
      return Px(1.0 * unit) + " " + Px(2.5 * unit);
  }
  return "";
}

}  // namespace

bool IsFinite(const Eigen::Vector2d& p) { return std::isfinite(p.x()) && std::isfinite(p.y()); }

std::string EscapeXml(const std::string& text) {
  std::string out;
  out.reserve(text.size());
  for (const char c : text) {
    switch (c) {
      case '&':
        out += "&amp;";
        break;
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '"':
        out += "&quot;";
        break;
      case '\'':
        out += "&apos;";
        break;
      default:
        // Control characters are not allowed in XML 1.0 text; write them as spaces.
        out += (static_cast<unsigned char>(c) < 0x20 && c != '\t' && c != '\n') ? ' ' : c;
    }
  }
  return out;
}

std::string Px(double value) {
  char buffer[32];
  std::snprintf(buffer, sizeof(buffer), "%.2f", value);
  std::string text(buffer);
  while (!text.empty() && text.back() == '0') text.pop_back();
  if (!text.empty() && text.back() == '.') text.pop_back();
  if (text == "-0") text = "0";
  return text;
}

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

void AppendLayer(const PlotLayer& layer, const PlotFrame& frame, PlotView view, std::string* svg) {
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
    *svg += "<path" + StrokeAttributes(layer.color, layer.stroke_width, layer.opacity, layer.dash) +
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
    *svg +=
        "<path" +
        StrokeAttributes(layer.color, 2.0 * layer.point_radius, layer.opacity, PlotDash::kSolid) +
        " d=\"" + dots.d() + close;
  }
}

}  // namespace internal
}  // namespace cairn
