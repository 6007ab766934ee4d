#ifndef CAIRN_BENCHMARKS_BATCH_ROW_H_
#define CAIRN_BENCHMARKS_BATCH_ROW_H_

#include <limits>
#include <string>
#include <vector>

namespace cairn {
namespace internal {

// One dataset's result in cairn_bench_batch: cairn's optimizer and the plain Ceres baseline on
// the same graph. chi2 is g2o's (2 * Ceres cost); seconds are Ceres' total_time_in_seconds of
// the solve only. Values not measured (the file failed to read, a solver failed) are NaN / -1
// and print as "-" and JSON null.
struct BatchRow {
  static constexpr double kUnknown = std::numeric_limits<double>::quiet_NaN();

  std::string dataset;  // file base name
  std::string path;
  bool read_ok = false;
  std::string error;  // why reading or a solve failed; empty when all went well

  int vertices = -1;
  int edges = -1;
  int repaired_information = 0;        // information matrices projected (--repair_information)
  int skipped_lines = 0;               // lines of unknown tags (--skip_unknown_tags)
  bool vertices_from_factors = false;  // no VERTEX lines: initial guess from a spanning tree

  double initial_chi2 = kUnknown;           // cairn's, at the file's estimates
  double baseline_initial_chi2 = kUnknown;  // must equal initial_chi2 (same error, same poses)
  double final_chi2 = kUnknown;
  double baseline_final_chi2 = kUnknown;
  int iterations = -1;
  int baseline_iterations = -1;
  double solve_seconds = kUnknown;
  double baseline_solve_seconds = kUnknown;
  std::string termination;
  std::string baseline_termination;
  // Time each solver took to first reach the worse of the two final chi2 (so a solver that
  // converges further is not charged for the extra digits): "time to the common chi2".
  double common_chi2 = kUnknown;
  double seconds_to_common = kUnknown;
  double baseline_seconds_to_common = kUnknown;
  double peak_rss_mb = kUnknown;  // process peak so far (getrusage ru_maxrss), after this dataset

  double Speedup() const { return baseline_solve_seconds / solve_seconds; }  // > 1: cairn faster
  double SpeedupToCommon() const { return baseline_seconds_to_common / seconds_to_common; }
  double FinalChi2RelativeDifference() const {
    return Chi2RelativeDifference(final_chi2, baseline_final_chi2);
  }

  // |a - b| / max(|a|, |b|, 1). chi2 is dimensionless; below 1 (a near-perfect fit, e.g. a
  // noise-free graph) the absolute difference is what matters, not the ratio of two round-offs.
  static double Chi2RelativeDifference(double a, double b);
};

// The table's column header lines; FormatTableRow gives one line per row (no newline).
std::string FormatTableHeader();
std::string FormatTableRow(const BatchRow& row);

// A JSON array with one object per row.
std::string FormatJson(const std::vector<BatchRow>& rows);

}  // namespace internal
}  // namespace cairn

#endif  // CAIRN_BENCHMARKS_BATCH_ROW_H_
