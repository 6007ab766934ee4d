// cairn_bench_batch: for every pose-graph file in a directory, optimizes it with cairn and with a
// plain Ceres baseline (benchmarks/ceres_baseline.h) in the same process, and prints a table of
// chi2, iterations, solve time, speedup and peak memory; --json writes the rows.
//
//   cairn_bench_batch --data_dir=DIR [--datasets=sphere2500,intel] [--json=PATH] [--threads=N]
//
// Each file is read once; cairn optimizes a copy, the baseline its own copy of the poses, so both
// start from the file's estimates. Times are Ceres' total_time_in_seconds (solve only). A file
// that fails to read is reported with its error and the run goes on; the exit code is non-zero
// only for bad flags (or an unwritable --json path).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <string>
#include <vector>

#include <ceres/version.h>
#include <gflags/gflags.h>
#include <glog/logging.h>

#include "benchmarks/batch_row.h"
#include "benchmarks/ceres_baseline.h"
#include "cairn/cli/datasets.h"
#include "cairn/cli/failure.h"
#include "cairn/cli/json_output.h"
#include "cairn/cli/peak_memory.h"
#include "cairn/cli/startup.h"
#include "cairn/core/graph_io.h"
#include "cairn/factors/builtin_factors.h"
#include "cairn/solvers/optimizer.h"

namespace {

const cairn::OptimizerOptions kDefaultOptions = cairn::OptimizerOptions::FromEstimates();
const cairn::ReadOptions kDefaultReadOptions;

}  // namespace

DEFINE_string(data_dir, "", "directory of the datasets (.g2o and .graph files); required");
DEFINE_string(datasets, "",
              "comma-separated base names to run (e.g. sphere2500,intel); empty: all");
DEFINE_string(json, "", "write the rows as a JSON array to this path (atomically)");
DEFINE_string(solver, cairn::AlgorithmName(kDefaultOptions.algorithm),
              "cairn's algorithm: lm, gn, dogleg");
DEFINE_string(sparse_library, cairn::SparseLibraryName(kDefaultOptions.sparse_library),
              "cairn's sparse Cholesky: suitesparse or eigen (the baseline keeps Ceres' default)");
DEFINE_int32(threads, kDefaultOptions.num_threads,
             "threads for cairn and, so that speedup compares like with like, the baseline");
DEFINE_int32(max_iterations, kDefaultOptions.max_iterations,
             "cairn's maximum iterations (the baseline keeps the Ceres examples' 200)");
DEFINE_int32(repetitions, 3,
             "solves per dataset and solver, alternating which goes first; the fastest counts");
DEFINE_bool(repair_information, kDefaultReadOptions.repair_information,
            "project non-positive-definite information matrices instead of rejecting the file");
DEFINE_bool(skip_unknown_tags, kDefaultReadOptions.skip_unknown_tags,
            "warn once per unknown tag and skip its lines instead of rejecting the file");

namespace {

constexpr char kUsage[] =
    "cairn vs. a plain Ceres baseline on pose-graph datasets:\n"
    "  cairn_bench_batch --data_dir=DIR [--datasets=a,b] [--json=PATH] [--threads=N]";

// Relative final-chi2 difference under which cairn and the baseline count as agreeing.
constexpr double kAgreementTolerance = 1e-6;

void AppendError(const std::string& message, cairn::internal::BatchRow* row) {
  row->error += (row->error.empty() ? "" : "; ") + message;
}

// Seconds at which `trace` first reaches chi2 <= target (relative slack for round-off), or
// infinity if it never does.
double SecondsToReach(const std::vector<cairn::IterationRecord>& trace, double target) {
  for (const cairn::IterationRecord& record : trace) {
    if (record.chi2 <= target * (1.0 + 1e-12)) return record.seconds;
  }
  return std::numeric_limits<double>::infinity();
}

// Records one solve of `solver` ("cairn" or "baseline") in `result`, keeping the fastest one,
// and its trace; a solve that failed before solving leaves only its error in `row`.
template <typename Summary>
void Record(const char* solver, const cairn::Status& status, const Summary& summary,
            cairn::internal::BatchRow* row, cairn::internal::BatchRow::Solver* result,
            std::vector<cairn::IterationRecord>* trace) {
  if (!status.ok()) AppendError(std::string(solver) + ": " + status.message(), row);
  if (!status.ok() && summary.termination.empty()) return;
  result->initial_chi2 = summary.initial_chi2;
  result->final_chi2 = summary.final_chi2;
  result->iterations = summary.iterations;
  result->solve_seconds = std::min(result->solve_seconds, summary.solve_seconds);
  result->termination = summary.termination;
  *trace = summary.trace;
}

// One repetition: both solvers from the file's estimates, cairn on a copy, `cairn_first` or not.
void SolveBoth(const cairn::PoseGraph& graph, const cairn::OptimizerOptions& options,
               const cairn::internal::CeresBaselineOptions& baseline_options, bool cairn_first,
               cairn::internal::BatchRow* row) {
  std::vector<cairn::IterationRecord> cairn_trace, baseline_trace;
  for (int turn = 0; turn < 2; ++turn) {
    if ((turn == 0) == cairn_first) {
      cairn::PoseGraph copy = graph;
      cairn::OptimizerSummary summary;
      const cairn::Status status = cairn::Optimize(&copy, options, &summary);
      Record("cairn", status, summary, row, &row->cairn, &cairn_trace);
    } else {
      cairn::internal::CeresBaselineSummary summary;
      const cairn::Status status =
          cairn::internal::SolveCeresBaseline(graph, baseline_options, &summary);
      Record("baseline", status, summary, row, &row->baseline, &baseline_trace);
    }
  }
  if (cairn_trace.empty() || baseline_trace.empty()) return;
  row->common_chi2 = std::max(cairn_trace.back().chi2, baseline_trace.back().chi2);
  row->cairn.seconds_to_common =
      std::min(row->cairn.seconds_to_common, SecondsToReach(cairn_trace, row->common_chi2));
  row->baseline.seconds_to_common =
      std::min(row->baseline.seconds_to_common, SecondsToReach(baseline_trace, row->common_chi2));
}

cairn::internal::BatchRow RunDataset(
    const cairn::cli::DatasetFile& dataset, const cairn::FactorRegistry& registry,
    const cairn::ReadOptions& read_options, const cairn::OptimizerOptions& options,
    const cairn::internal::CeresBaselineOptions& baseline_options) {
  cairn::internal::BatchRow row;
  row.dataset = dataset.name;
  row.path = dataset.path;
  if (dataset.path.empty()) {
    row.error = "no .g2o or .graph file named '" + dataset.name + "' in " + FLAGS_data_dir;
    return row;
  }
  cairn::PoseGraph graph(&registry);
  cairn::ReadReport report;
  const cairn::Status status =
      cairn::ReadGraph(dataset.path, cairn::GraphFormat::kAuto, read_options, &graph, &report);
  if (!status.ok()) {
    row.error = status.message();
    row.peak_rss_mb = cairn::cli::PeakRssMegabytes();
    return row;
  }
  row.read_ok = true;
  row.vertices = static_cast<int>(graph.vertices().size());
  row.edges = static_cast<int>(graph.factors().size());
  row.repaired_information = report.repaired_information;
  row.skipped_lines = report.skipped_lines;
  row.vertices_from_factors = report.vertices_from_factors;
  // Alternate which solver goes first, so neither always pays the process's warm-up (page
  // faults, thread start, CHOLMOD workspace), and keep each one's fastest solve.
  for (cairn::internal::BatchRow::Solver* solver : {&row.cairn, &row.baseline}) {
    solver->solve_seconds = solver->seconds_to_common = std::numeric_limits<double>::infinity();
  }
  for (int repetition = 0; repetition < FLAGS_repetitions; ++repetition) {
    SolveBoth(graph, options, baseline_options, /*cairn_first=*/repetition % 2 == 0, &row);
  }
  for (cairn::internal::BatchRow::Solver* solver : {&row.cairn, &row.baseline}) {
    for (double* seconds : {&solver->solve_seconds, &solver->seconds_to_common}) {
      if (std::isinf(*seconds)) *seconds = cairn::internal::BatchRow::kUnknown;  // never measured
    }
  }
  row.peak_rss_mb = cairn::cli::PeakRssMegabytes();
  return row;
}

// Says, after the table, where cairn and the baseline disagree or did not both converge.
void PrintAgreement(const std::vector<cairn::internal::BatchRow>& rows) {
  int compared = 0;
  for (const cairn::internal::BatchRow& row : rows) {
    if (!row.read_ok) continue;
    ++compared;
    const cairn::internal::BatchRow::Solver& c = row.cairn;
    const cairn::internal::BatchRow::Solver& b = row.baseline;
    const double initial_difference =
        cairn::internal::BatchRow::Chi2RelativeDifference(c.initial_chi2, b.initial_chi2);
    if (!(initial_difference <= 1e-9)) {
      std::printf(
          "note: %s: initial chi2 differs (cairn %.12g, baseline %.12g): not the same error\n",
          row.dataset.c_str(), c.initial_chi2, b.initial_chi2);
    }
    const bool both_converged = c.termination == "CONVERGENCE" && b.termination == "CONVERGENCE";
    const double difference = row.FinalChi2RelativeDifference();
    if (!(difference <= kAgreementTolerance)) {
      std::printf("note: %s: final chi2 differs by %.2e relative (cairn %s, baseline %s)\n",
                  row.dataset.c_str(), difference, c.termination.c_str(), b.termination.c_str());
    } else if (!both_converged) {
      std::printf("note: %s: final chi2 agrees but termination is cairn %s, baseline %s\n",
                  row.dataset.c_str(), c.termination.c_str(), b.termination.c_str());
    }
  }
  std::printf("compared %d dataset(s); agreement tolerance %.0e relative on final chi2\n", compared,
              kAgreementTolerance);
}

}  // namespace

int main(int argc, char** argv) {
  // As cairn's other executables: caps CHOLMOD's OpenMP team (both solvers use CHOLMOD).
  cairn::cli::Start(kUsage, &argc, &argv, cairn::cli::OpenMp::kLimitThreads, {"data_dir"});
  if (argc > 1) return cairn::cli::Fail(std::string("unexpected argument '") + argv[1] + "'");
  if (FLAGS_repetitions < 1) return cairn::cli::Fail("--repetitions must be >= 1");
  cairn::OptimizerOptions options = cairn::OptimizerOptions::FromEstimates();
  options.max_iterations = FLAGS_max_iterations;
  options.num_threads = FLAGS_threads;
  cairn::Status status = cairn::ParseAlgorithm(FLAGS_solver, &options.algorithm);
  if (status.ok())
    status = cairn::ParseSparseLibrary(FLAGS_sparse_library, &options.sparse_library);
  if (status.ok()) status = options.Validate();
  if (!status.ok()) return cairn::cli::Fail(status);
  cairn::internal::CeresBaselineOptions baseline_options;
  baseline_options.num_threads = FLAGS_threads;
  cairn::ReadOptions read_options;
  read_options.repair_information = FLAGS_repair_information;
  read_options.skip_unknown_tags = FLAGS_skip_unknown_tags;

  std::vector<cairn::cli::DatasetFile> datasets;
  status = cairn::cli::FindDatasets(FLAGS_data_dir, FLAGS_datasets, &datasets);
  if (!status.ok()) return cairn::cli::Fail(status.WithPrefix("--data_dir"));

  cairn::FactorRegistry registry;
  status = cairn::RegisterBuiltinFactors(&registry);
  CHECK(status.ok()) << status.message();  // built-ins into an empty registry cannot clash

  const char* omp_thread_limit = std::getenv("OMP_THREAD_LIMIT");
  std::printf(
      "Ceres %s; cairn: %s, %s, max %d iterations; baseline: LM, SPARSE_NORMAL_CHOLESKY, max %d "
      "iterations; %d thread(s); OpenMP %s\n",
      CERES_VERSION_STRING, cairn::AlgorithmName(options.algorithm),
      cairn::SparseLibraryName(options.sparse_library), options.max_iterations,
      baseline_options.max_num_iterations, options.num_threads,
      omp_thread_limit == nullptr ? "serial" : "capped by OMP_THREAD_LIMIT");
  std::printf("%s\n", cairn::internal::FormatTableHeader().c_str());
  std::fflush(stdout);
  std::vector<cairn::internal::BatchRow> rows;
  for (const cairn::cli::DatasetFile& dataset : datasets) {
    rows.push_back(RunDataset(dataset, registry, read_options, options, baseline_options));
    std::printf("%s\n", cairn::internal::FormatTableRow(rows.back()).c_str());
    std::fflush(stdout);
  }
  if (datasets.empty()) std::printf("(no .g2o or .graph files in %s)\n", FLAGS_data_dir.c_str());
  PrintAgreement(rows);

  if (!FLAGS_json.empty()) {
    cairn::cli::ExitIfError(cairn::cli::WriteJson(FLAGS_json, rows).WithPrefix("--json"));
    std::printf("wrote %s\n", FLAGS_json.c_str());
  }
  return 0;
}
