// cairn_bench_robust: robust kernels against planted wrong loop closures. For each dataset and
// outlier fraction it plants random loop closures (PlantOutlierLoopClosures) into the file's
// graph and optimizes it from the file's guess with each kernel on the loop closures. It
// reports the chi2 of the correct edges at the result and the trajectory error against the
// outlier-free optimum (ATE after SE3 alignment), next to that optimum's own chi2; --json writes
// the rows.
//
//   cairn_bench_robust --data_dir=../shared/datasets --datasets=intel,sphere2500
//       --outlier_fractions=0.05,0.1,0.2 --kernels=none,huber,cauchy,tukey,dcs --width=1
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include <gflags/gflags.h>

#include "benchmarks/graph_ate.h"
#include "cairn/cli/datasets.h"
#include "cairn/cli/failure.h"
#include "cairn/cli/json_output.h"
#include "cairn/cli/list_flags.h"
#include "cairn/cli/markdown_table.h"
#include "cairn/cli/peak_memory.h"
#include "cairn/cli/startup.h"
#include "cairn/core/robust_kernel.h"
#include "cairn/core/text_fields.h"
#include "cairn/factors/builtin_factors.h"
#include "cairn/solvers/optimizer.h"
#include "cairn/toolkit/simulation.h"

DEFINE_string(data_dir, "", "directory of the datasets; required");
DEFINE_string(datasets, "intel,sphere2500", "comma-separated base names");
DEFINE_string(outlier_fractions, "0.05,0.1,0.2",
              "fractions of the loop closures that are planted outliers");
DEFINE_string(kernels, "none,huber,cauchy,tukey,dcs", "robust kernels on the loop closures");
DEFINE_double(width, 1.0, "kernel width in whitened-error units (robust_kernel.h)");
DEFINE_double(reach, 10.0, "outlier translations uniform within this many metres per axis");
DEFINE_uint32(seed, 1, "outlier seed");
DEFINE_string(json, "", "write the rows as a JSON array to this path");

namespace {

// One row: a kernel on the dataset with a fraction of planted outliers.
struct Row {
  std::string dataset;
  double outlier_fraction = 0;
  int outliers = 0;
  std::string kernel;
  double width = 0;           // the kernel's, whitened-error units
  double reference_chi2 = 0;  // correct edges at the outlier-free optimum
  double inlier_chi2 = 0;     // correct edges at this result
  double ate_to_reference = 0;
  int iterations = 0;
  double solve_seconds = 0;
};
CAIRN_CLI_JSON_FIELDS(Row, dataset, outlier_fraction, outliers, kernel, width, reference_chi2,
                      inlier_chi2, ate_to_reference, iterations, solve_seconds)

int LoopClosureCount(const cairn::PoseGraph& graph) {
  int count = 0;
  for (const cairn::Factor& factor : graph.factors()) {
    count += cairn::IsBinaryFactor(factor) &&
             cairn::ClassifyEdge(factor) == cairn::EdgeKind::kLoopClosure;
  }
  return count;
}

// chi2 of `inliers`' factors at `result`'s poses.
cairn::Status InlierChi2(const cairn::PoseGraph& inliers, const cairn::PoseGraph& result,
                         double* chi2) {
  cairn::PoseGraph at_result = inliers;
  for (const cairn::Vertex& vertex : result.vertices()) {
    CAIRN_RETURN_IF_ERROR(at_result.SetEstimate(vertex.id, vertex.estimate.data()));
  }
  return cairn::ComputeChi2(at_result, chi2);
}

// Prints the row in the table, flushed so that a long run shows its progress.
void PrintRow(const Row& row) {
  std::printf("| %s | %.2f | %d | %s | %.6g | %.6g | %.4g | %d | %.3f |\n", row.dataset.c_str(),
              row.outlier_fraction, row.outliers, row.kernel.c_str(), row.reference_chi2,
              row.inlier_chi2, row.ate_to_reference, row.iterations, row.solve_seconds);
  std::fflush(stdout);
}

// Every fraction and kernel on `original`, one row each.
cairn::Status RunDataset(const std::string& name, const std::vector<double>& fractions,
                         const cairn::PoseGraph& original, std::vector<Row>* rows) {
  cairn::PoseGraph reference = original;
  cairn::OptimizerSummary summary;
  CAIRN_RETURN_IF_ERROR(
      cairn::Optimize(&reference, cairn::OptimizerOptions::FromEstimates(), &summary));
  const double reference_chi2 = summary.final_chi2;
  const int loops = LoopClosureCount(original);
  for (const double fraction : fractions) {
    cairn::OutlierOptions planting;
    planting.count = std::llround(loops * fraction / (1.0 - fraction));
    planting.reach = FLAGS_reach;
    planting.seed = FLAGS_seed;
    cairn::PoseGraph corrupted = original;
    CAIRN_RETURN_IF_ERROR(cairn::PlantOutlierLoopClosures(planting, &corrupted, nullptr));
    for (const std::string& kernel_name : cairn::cli::SplitList(FLAGS_kernels)) {
      cairn::RobustKernel kernel;
      CAIRN_RETURN_IF_ERROR(cairn::ParseRobustKernelType(kernel_name, &kernel.type));
      kernel.width = FLAGS_width;
      cairn::PoseGraph graph = corrupted;
      CAIRN_RETURN_IF_ERROR(cairn::SetLoopClosureRobustKernels(kernel, &graph, nullptr));
      CAIRN_RETURN_IF_ERROR(
          cairn::Optimize(&graph, cairn::OptimizerOptions::FromEstimates(), &summary));
      Row row;
      row.dataset = name;
      row.kernel = kernel_name;
      row.width = kernel.width;
      row.outlier_fraction = fraction;
      row.outliers = static_cast<int>(planting.count);
      row.reference_chi2 = reference_chi2;
      row.iterations = summary.iterations;
      row.solve_seconds = summary.solve_seconds;
      CAIRN_RETURN_IF_ERROR(InlierChi2(original, graph, &row.inlier_chi2));
      CAIRN_RETURN_IF_ERROR(cairn::internal::GraphAteRmse(
          graph, reference, cairn::AlignmentType::kSE3, &row.ate_to_reference));
      PrintRow(row);
      rows->push_back(row);
    }
  }
  return cairn::Status::Ok();
}

// --outlier_fractions, each in [0, 1).
cairn::Status ParseFractions(std::vector<double>* fractions) {
  CAIRN_RETURN_IF_ERROR(
      cairn::cli::ParseNumberList("outlier_fractions", FLAGS_outlier_fractions, fractions));
  for (const double fraction : *fractions) {
    if (!(fraction >= 0.0 && fraction < 1.0)) {
      return cairn::Status::InvalidArgument(
          "--outlier_fractions: " + cairn::FormatDouble(fraction) + " is not a fraction in [0, 1)");
    }
  }
  return cairn::Status::Ok();
}

}  // namespace

int main(int argc, char** argv) {
  cairn::cli::Start("robust kernels against planted outliers: cairn_bench_robust --data_dir=DIR",
                    &argc, &argv, cairn::cli::OpenMp::kLimitThreads, {"data_dir"});
  std::vector<double> fractions;
  cairn::cli::ExitIfError(ParseFractions(&fractions));
  cairn::FactorRegistry registry;
  cairn::cli::ExitIfError(cairn::RegisterBuiltinFactors(&registry));
  cairn::cli::PrintMarkdownHeader({"dataset", "outlier fraction", "outliers", "kernel",
                                   "chi2 correct edges, outlier-free optimum",
                                   "chi2 correct edges, result", "ATE to outlier-free optimum (m)",
                                   "iterations", "solve s"});
  std::vector<Row> rows;
  cairn::cli::ExitIfError(cairn::cli::ForEachDataset(
      FLAGS_data_dir, FLAGS_datasets, registry,
      [&](const cairn::cli::DatasetFile& file, const cairn::PoseGraph& graph) {
        return RunDataset(file.name, fractions, graph, &rows);
      }));
  std::printf("peak RSS %.1f MB\n", cairn::cli::PeakRssMegabytes());
  cairn::cli::ExitIfError(cairn::cli::WriteJson(FLAGS_json, rows));
  return 0;
}
