#include "benchmarks/batch_row.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace cairn {
namespace internal {
namespace {

// printf into a std::string.
template <typename... Args>
std::string Format(const char* format, Args... args) {
  const int size = std::snprintf(nullptr, 0, format, args...);
  std::string out(size, '\0');
  std::snprintf(out.data(), size + 1, format, args...);
  return out;
}

// A number in `width` columns, "-" when unknown (NaN, or a negative count).
std::string Number(double value, int width, const char* format) {
  if (!std::isfinite(value)) return Format("%*s", width, "-");
  return Format(format, width, value);
}

std::string Count(int value, int width) {
  return value < 0 ? Format("%*s", width, "-") : Format("%*d", width, value);
}

// Column layout shared by the header and the rows.
constexpr char kHeaderFormat[] =
    "%-18s %6s %6s %13s %16s %16s %6s %6s %9s %9s %7s %9s %9s %7s %-29s %8s %9s";

// A count as JSON: null when unknown (negative).
cli::Json CountJson(int value) { return value < 0 ? cli::Json() : cli::Json(value); }

}  // namespace

double BatchRow::Chi2RelativeDifference(double a, double b) {
  return std::abs(a - b) / std::max({std::abs(a), std::abs(b), 1.0});
}

std::string FormatTableHeader() {
  return Format(kHeaderFormat, "dataset", "V", "E", "initial chi2", "final chi2 cairn",
                "final chi2 base", "it c", "it b", "solve c s", "solve b s", "speedup", "common c",
                "common b", "speedup", "termination cairn/base", "RSS MB", "chi2 rdiff");
}

std::string FormatTableRow(const BatchRow& row) {
  if (!row.read_ok) return Format("%-18s error: %s", row.dataset.c_str(), row.error.c_str());
  const BatchRow::Solver& c = row.cairn;
  const BatchRow::Solver& b = row.baseline;
  std::string termination = (c.termination.empty() ? "-" : c.termination) + "/" +
                            (b.termination.empty() ? "-" : b.termination);
  std::string line =
      Format("%-18s ", row.dataset.c_str()) + Count(row.vertices, 6) + " " + Count(row.edges, 6) +
      " " + Number(c.initial_chi2, 13, "%*.6g") + " " + Number(c.final_chi2, 16, "%*.10g") + " " +
      Number(b.final_chi2, 16, "%*.10g") + " " + Count(c.iterations, 6) + " " +
      Count(b.iterations, 6) + " " + Number(c.solve_seconds, 9, "%*.4f") + " " +
      Number(b.solve_seconds, 9, "%*.4f") + " " + Number(row.Speedup(), 7, "%*.2f") + " " +
      Number(c.seconds_to_common, 9, "%*.4f") + " " + Number(b.seconds_to_common, 9, "%*.4f") +
      " " + Number(row.SpeedupToCommon(), 7, "%*.2f") + " " +
      Format("%-29s ", termination.c_str()) + Number(row.peak_rss_mb, 8, "%*.1f") + " " +
      Number(row.FinalChi2RelativeDifference(), 9, "%*.1e");
  if (!row.error.empty()) line += "  error: " + row.error;
  return line;
}

void to_json(cli::Json& json, const BatchRow& row) {
  // "key" for cairn's value and "baseline_key" for the baseline's, side by side.
  const auto both = [&](const std::string& key, const auto& value) {
    json[key] = value(row.cairn);
    json["baseline_" + key] = value(row.baseline);
  };
  using Solver = BatchRow::Solver;
  json = {{"dataset", row.dataset},
          {"path", row.path},
          {"vertices", CountJson(row.vertices)},
          {"edges", CountJson(row.edges)}};
  both("initial_chi2", [](const Solver& s) { return s.initial_chi2; });
  both("final_chi2", [](const Solver& s) { return s.final_chi2; });
  json["final_chi2_relative_difference"] = row.FinalChi2RelativeDifference();
  both("iterations", [](const Solver& s) { return CountJson(s.iterations); });
  both("solve_seconds", [](const Solver& s) { return s.solve_seconds; });
  json["speedup"] = row.Speedup();
  json["common_chi2"] = row.common_chi2;
  both("seconds_to_common_chi2", [](const Solver& s) { return s.seconds_to_common; });
  json["speedup_to_common_chi2"] = row.SpeedupToCommon();
  json["peak_rss_mb"] = row.peak_rss_mb;
  both("termination", [](const Solver& s) { return s.termination; });
  json["converged"] = row.cairn.termination == "CONVERGENCE" &&
                      row.baseline.termination == "CONVERGENCE";  // both solvers
  json.update({{"repaired_information", row.repaired_information},
               {"skipped_lines", row.skipped_lines},
               {"vertices_from_factors", row.vertices_from_factors},
               {"error", row.error}});
}

}  // namespace internal
}  // namespace cairn
