#include "benchmarks/batch_row.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "cairn/toolkit/json_writer.h"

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

// null for unknown values, so consumers do not mistake -1 or NaN for a measurement.
void AddCount(const std::string& key, int value, JsonObject* json) {
  if (value < 0) {
    json->Add(key, BatchRow::kUnknown);
  } else {
    json->Add(key, value);
  }
}

}  // namespace

double BatchRow::Chi2RelativeDifference(double a, double b) {
  return std::abs(a - b) / std::max({std::abs(a), std::abs(b), 1.0});
}

std::string FormatTableHeader() {
  return Format(kHeaderFormat, "dataset", "V", "E", "initial chi2", "final chi2 cairn",
                "final chi2 base", "it c", "it b", "solve c s", "solve b s", "speedup", "common c", "common b",
                "speedup",
                "termination cairn/base", "RSS MB", "chi2 rdiff");
}

std::string FormatTableRow(const BatchRow& row) {
  if (!row.read_ok) return Format("%-18s error: %s", row.dataset.c_str(), row.error.c_str());
  std::string termination = (row.termination.empty() ? "-" : row.termination) + "/" +
                            (row.baseline_termination.empty() ? "-" : row.baseline_termination);
  std::string line =
      Format("%-18s ", row.dataset.c_str()) + Count(row.vertices, 6) + " " + Count(row.edges, 6) +
      " " + Number(row.initial_chi2, 13, "%*.6g") + " " + Number(row.final_chi2, 16, "%*.10g") +
      " " + Number(row.baseline_final_chi2, 16, "%*.10g") + " " + Count(row.iterations, 6) + " " +
      Count(row.baseline_iterations, 6) + " " + Number(row.solve_seconds, 9, "%*.4f") + " " +
      Number(row.baseline_solve_seconds, 9, "%*.4f") + " " + Number(row.Speedup(), 7, "%*.2f") +
      " " + Number(row.seconds_to_common, 9, "%*.4f") + " " +
      Number(row.baseline_seconds_to_common, 9, "%*.4f") + " " +
      Number(row.SpeedupToCommon(), 7, "%*.2f") + " " + Format("%-29s ", termination.c_str()) + Number(row.peak_rss_mb, 8, "%*.1f") + " " +
      Number(row.FinalChi2RelativeDifference(), 9, "%*.1e");
  if (!row.error.empty()) line += "  error: " + row.error;
  return line;
}

std::string FormatJson(const std::vector<BatchRow>& rows) {
  std::string out = "[\n";
  for (size_t i = 0; i < rows.size(); ++i) {
    const BatchRow& row = rows[i];
    JsonObject json;
    json.Add("dataset", row.dataset).Add("path", row.path);
    AddCount("vertices", row.vertices, &json);
    AddCount("edges", row.edges, &json);
    json.Add("initial_chi2", row.initial_chi2)
        .Add("baseline_initial_chi2", row.baseline_initial_chi2)
        .Add("final_chi2", row.final_chi2)
        .Add("baseline_final_chi2", row.baseline_final_chi2)
        .Add("final_chi2_relative_difference", row.FinalChi2RelativeDifference());
    AddCount("iterations", row.iterations, &json);
    AddCount("baseline_iterations", row.baseline_iterations, &json);
    json.Add("solve_seconds", row.solve_seconds)
        .Add("baseline_solve_seconds", row.baseline_solve_seconds)
        .Add("speedup", row.Speedup())
        .Add("common_chi2", row.common_chi2)
        .Add("seconds_to_common_chi2", row.seconds_to_common)
        .Add("baseline_seconds_to_common_chi2", row.baseline_seconds_to_common)
        .Add("speedup_to_common_chi2", row.SpeedupToCommon())
        .Add("peak_rss_mb", row.peak_rss_mb)
        .Add("termination", row.termination)
        .Add("baseline_termination", row.baseline_termination)
        .Add("repaired_information", row.repaired_information)
        .Add("skipped_lines", row.skipped_lines)
        .Add("vertices_from_factors", row.vertices_from_factors)
        .Add("error", row.error);
    out += "  " + json.ToString() + (i + 1 < rows.size() ? ",\n" : "\n");
  }
  return out + "]\n";
}

}  // namespace internal
}  // namespace cairn
