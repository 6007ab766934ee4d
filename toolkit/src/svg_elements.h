#ifndef CAIRN_TOOLKIT_SRC_SVG_ELEMENTS_H_
#define CAIRN_TOOLKIT_SRC_SVG_ELEMENTS_H_

#include <string>

#include <Eigen/Core>

#include "cairn/toolkit/svg_plot.h"

namespace cairn {
namespace internal {

// The SVG text RenderSvgPlot writes: numbers, attributes, text and the layers' paths.

bool IsFinite(const Eigen::Vector2d& p);

// `text` with XML's special characters escaped (control characters become spaces).
std::string EscapeXml(const std::string& text);

// A pixel quantity for attributes: at most two decimals, trailing zeros dropped.
std::string Px(double value);

// Round caps and joins: dense runs of short segments read as smooth curves, and zero-length
// subpaths are drawn as dots.
std::string StrokeAttributes(const std::string& color, double stroke_width, double opacity,
                             PlotDash dash);

// Appends a <text> element at (x, y) pixels; `extra` holds further attributes.
void AppendText(double x, double y, const std::string& anchor, const std::string& text,
                const std::string& extra, std::string* svg);

// One layer's geometry as one <path> (plus one for its points), clipped to the area.
void AppendLayer(const PlotLayer& layer, const PlotFrame& frame, PlotView view, std::string* svg);

}  // namespace internal
}  // namespace cairn

#endif  // CAIRN_TOOLKIT_SRC_SVG_ELEMENTS_H_
