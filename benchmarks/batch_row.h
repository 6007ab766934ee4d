#ifndef CAIRN_BENCHMARKS_BATCH_ROW_H_
#define CAIRN_BENCHMARKS_BATCH_ROW_H_

#include <limits>
#include <string>
#include <vector>

#include "cairn/cli/json_output.h"

namespace cairn {
namespace internal {

// One dataset's result in cairn_bench_batch: cairn's optimizer and the plain Ceres baseline on
// the same graph. chi2 is g2o's (2 * Ceres cost); seconds are Ceres' total_time_in_seconds of
// the solve only. Values not measured (the file failed to read, a solver failed) are NaN / -1
// and print as "-" and JSON null.
struct BatchRow {
  static constexpr double kUnknown = std::numeric_limits<double>::quiet_NaN();

  // One solver's (cairn's or the baseline's) result, its fastest solve.
  struct Solver {
    double initial_chi2 = kUnknown;  // at the file's estimates: the same for both solvers
    double final_chi2 = kUnknown;
    int iterations = -1;
    double solve_seconds = kUnknown;
    std::string termination;
    // Time to first reach the worse of the two final chi2 (so a solver that converges further is
    // not charged for the extra digits): "time to the common chi2".
    double seconds_to_common = kUnknown;
  };

  std::string dataset;  // file base name
  std::string path;
  bool read_ok = false;
  std::string error;  // why reading or a solve failed; empty when all went well

  int vertices = -1;
  int edges = -1;
  int repaired_information = 0;        // information matrices projected (--repair_information)
  int skipped_lines = 0;               // lines of unknown tags (--skip_unknown_tags)
  bool vertices_from_factors = false;  // no VERTEX lines: initial guess from a spanning tree

  Solver cairn, baseline;
  double common_chi2 = kUnknown;
  double peak_rss_mb = kUnknown;  // process peak so far (getrusage ru_maxrss), after this dataset

  // > 1: cairn faster.
  double Speedup() const { return baseline.solve_seconds / cairn.solve_seconds; }
  double SpeedupToCommon() const { return baseline.seconds_to_common / cairn.seconds_to_common; }
  double FinalChi2RelativeDifference() const {
    return Chi2RelativeDifference(cairn.final_chi2, baseline.final_chi2);
  }

  // |a - b| / max(|a|, |b|, 1). chi2 is dimensionless; below 1 (a near-perfect fit, e.g. a
  // noise-free graph) the absolute difference is what matters, not the ratio of two round-offs.
  static double Chi2RelativeDifference(double a, double b);
};

// The table's column header lines; FormatTableRow gives one line per row (no newline).
std::string FormatTableHeader();
std::string FormatTableRow(const BatchRow& row);

// The row as a JSON object, unknown values null (so consumers do not mistake -1 or NaN for a
// measurement).
void to_json(cli::Json& json, const BatchRow& row);

}  // namespace internal
}  // namespace cairn

#endif  // CAIRN_BENCHMARKS_BATCH_ROW_H_
