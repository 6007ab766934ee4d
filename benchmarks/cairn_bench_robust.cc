// cairn_bench_robust: robust kernels against planted wrong loop closures. For each dataset and
// outlier fraction it plants random loop closures (PlantOutlierLoopClosures) into the file's
// graph and optimizes it from the file's guess with each kernel on the loop closures. It
// reports the chi2 of the correct edges at the result and the trajectory error against the
// outlier-free optimum (ATE after SE3 alignment), next to that optimum's own chi2; --json writes
// the rows.
//
//   cairn_bench_robust --data_dir=../shared/datasets --datasets=intel,sphere2500
//       --outlier_fractions=0.05,0.1,0.2 --kernels=none,huber,cauchy,tukey,dcs --width=1
#include <cstdio>
#include <cstdlib>
#include <sstream>
#include <string>
#include <vector>

#include <gflags/gflags.h>
#include <glog/logging.h>

#include "benchmarks/dataset_files.h"
#include "benchmarks/peak_memory.h"
#include "cairn/core/atomic_file.h"
#include "cairn/core/graph_io.h"
#include "cairn/toolkit/json_writer.h"
#include "cairn/toolkit/openmp_thread_limit.h"
#include "cairn/solvers/optimizer.h"
#include "cairn/core/robust_kernel.h"
#include "cairn/toolkit/simulation.h"
#include "cairn/toolkit/trajectory.h"
#include "cairn/toolkit/trajectory_evaluation.h"
#include "cairn/factors/builtin_factors.h"

DEFINE_string(data_dir, "", "directory of the datasets; required");
DEFINE_string(datasets, "intel,sphere2500", "comma-separated base names");
DEFINE_string(outlier_fractions, "0.05,0.1,0.2", "fractions of the loop closures that are planted outliers");
DEFINE_string(kernels, "none,huber,cauchy,tukey,dcs", "robust kernels on the loop closures");
DEFINE_double(width, 1.0, "kernel width in whitened-error units (robust_kernel.h)");
DEFINE_double(reach, 10.0, "outlier translations uniform within this many metres per axis");
DEFINE_uint32(seed, 1, "outlier seed");
DEFINE_string(json, "", "write the rows as a JSON array to this path");

namespace {

struct Row {
  std::string dataset, kernel;
  double fraction = 0;
  int outliers = 0;
  double reference_chi2 = 0;  // correct edges at the outlier-free optimum
  double inlier_chi2 = 0;     // correct edges at this result
  double ate_to_reference = 0;
  int iterations = 0;
  double seconds = 0;
};

std::vector<std::string> Split(const std::string& list) {
  std::vector<std::string> items;
  std::stringstream stream(list);
  for (std::string item; std::getline(stream, item, ',');) {
    if (!item.empty()) items.push_back(item);
  }
  return items;
}

int LoopClosureCount(const cairn::PoseGraph& graph) {
  int count = 0;
  for (const cairn::Factor& factor : graph.factors()) {
    count += cairn::IsBinaryFactor(factor) && cairn::ClassifyEdge(factor) == cairn::EdgeKind::kLoopClosure;
  }
  return count;
}

// chi2 of `inliers`' factors at `result`'s poses.
cairn::Status InlierChi2(const cairn::PoseGraph& inliers, const cairn::PoseGraph& result, double* chi2) {
  cairn::PoseGraph at_result = inliers;
  for (const cairn::Vertex& vertex : result.vertices()) {
    CAIRN_RETURN_IF_ERROR(at_result.SetEstimate(vertex.id, vertex.estimate.data()));
  }
  return cairn::ComputeChi2(at_result, chi2);
}

cairn::Status AteBetween(const cairn::PoseGraph& estimate, const cairn::PoseGraph& reference, double* rmse) {
  std::vector<cairn::PosePair> pairs;
  CAIRN_RETURN_IF_ERROR(cairn::AssociateById(cairn::TrajectoryFromGraph(estimate),
                                             cairn::TrajectoryFromGraph(reference), &pairs));
  cairn::AteResult ate;
  CAIRN_RETURN_IF_ERROR(cairn::ComputeAte(pairs, cairn::AlignmentType::kSE3, &ate));
  *rmse = ate.statistics.rmse;
  return cairn::Status::Ok();
}

cairn::Status RunDataset(const cairn::internal::DatasetFile& file, const cairn::FactorRegistry& registry,
                         std::vector<Row>* rows) {
  cairn::PoseGraph original(&registry);
  CAIRN_RETURN_IF_ERROR(cairn::ReadGraph(file.path, cairn::GraphFormat::kAuto, cairn::ReadOptions(), &original, nullptr));
  cairn::PoseGraph reference = original;
  cairn::OptimizerSummary summary;
  CAIRN_RETURN_IF_ERROR(cairn::Optimize(&reference, cairn::OptimizerOptions(), &summary));
  const double reference_chi2 = summary.final_chi2;
  const int loops = LoopClosureCount(original);
  for (const std::string& fraction_text : Split(FLAGS_outlier_fractions)) {
    char* end = nullptr;
    const double fraction = std::strtod(fraction_text.c_str(), &end);
    if (*end != '\0' || !(fraction >= 0.0 && fraction < 1.0)) {
      return cairn::Status::InvalidArgument("--outlier_fractions: '" + fraction_text + "' is not a fraction in [0, 1)");
    }
    cairn::OutlierOptions planting;
    planting.count = std::llround(loops * fraction / (1.0 - fraction));
    planting.reach = FLAGS_reach;
    planting.seed = FLAGS_seed;
    cairn::PoseGraph corrupted = original;
    CAIRN_RETURN_IF_ERROR(cairn::PlantOutlierLoopClosures(planting, &corrupted, nullptr));
    for (const std::string& kernel_name : Split(FLAGS_kernels)) {
      cairn::RobustKernel kernel;
      CAIRN_RETURN_IF_ERROR(cairn::ParseRobustKernelType(kernel_name, &kernel.type));
      kernel.width = FLAGS_width;
      cairn::PoseGraph graph = corrupted;
      CAIRN_RETURN_IF_ERROR(cairn::SetLoopClosureRobustKernels(kernel, &graph, nullptr));
      CAIRN_RETURN_IF_ERROR(cairn::Optimize(&graph, cairn::OptimizerOptions(), &summary));
      Row row;
      row.dataset = file.name;
      row.kernel = kernel_name;
      row.fraction = fraction;
      row.outliers = static_cast<int>(planting.count);
      row.reference_chi2 = reference_chi2;
      row.iterations = summary.iterations;
      row.seconds = summary.solve_seconds;
      CAIRN_RETURN_IF_ERROR(InlierChi2(original, graph, &row.inlier_chi2));
      CAIRN_RETURN_IF_ERROR(AteBetween(graph, reference, &row.ate_to_reference));
      std::printf("| %s | %.2f | %d | %s | %.6g | %.6g | %.4g | %d | %.3f |\n", row.dataset.c_str(), fraction,
                  row.outliers, kernel_name.c_str(), row.reference_chi2, row.inlier_chi2, row.ate_to_reference,
                  row.iterations, row.seconds);
      std::fflush(stdout);
      rows->push_back(row);
    }
  }
  return cairn::Status::Ok();
}

std::string RowsAsJson(const std::vector<Row>& rows) {
  std::string out = "[\n";
  for (size_t i = 0; i < rows.size(); ++i) {
    const Row& row = rows[i];
    cairn::JsonObject json;
    json.Add("dataset", row.dataset)
        .Add("outlier_fraction", row.fraction)
        .Add("outliers", row.outliers)
        .Add("kernel", row.kernel)
        .Add("width", FLAGS_width)
        .Add("reference_chi2", row.reference_chi2)
        .Add("inlier_chi2", row.inlier_chi2)
        .Add("ate_to_reference", row.ate_to_reference)
        .Add("iterations", row.iterations)
        .Add("solve_seconds", row.seconds);
    out += "  " + json.ToString() + (i + 1 < rows.size() ? ",\n" : "\n");
  }
  return out + "]\n";
}

}  // namespace

int main(int argc, char** argv) {
  cairn::ReexecWithOpenMpThreadLimit(argv);
  gflags::SetUsageMessage("robust kernels against planted outliers: cairn_bench_robust --data_dir=DIR");
  gflags::ParseCommandLineFlags(&argc, &argv, true);
  google::InitGoogleLogging(argv[0]);
  FLAGS_logtostderr = true;

  const auto fail = [](const cairn::Status& status) {
    std::fprintf(stderr, "cairn_bench_robust: %s\n", status.message().c_str());
    return 1;
  };
  if (FLAGS_data_dir.empty()) return fail(cairn::Status::InvalidArgument("--data_dir is required"));
  cairn::FactorRegistry registry;
  cairn::Status status = cairn::RegisterBuiltinFactors(&registry);
  std::vector<cairn::internal::DatasetFile> files;
  if (status.ok()) {
    status = cairn::internal::FindDatasets(FLAGS_data_dir, cairn::internal::SplitDatasetNames(FLAGS_datasets), &files);
  }
  if (!status.ok()) return fail(status);
  std::printf("| dataset | outlier fraction | outliers | kernel | chi2 correct edges, outlier-free optimum | "
              "chi2 correct edges, result | ATE to outlier-free optimum (m) | iterations | solve s |\n");
  std::printf("|---|---|---|---|---|---|---|---|---|\n");
  std::vector<Row> rows;
  for (const auto& file : files) {
    if (file.path.empty()) return fail(cairn::Status::NotFound(file.name + ": no such dataset in " + FLAGS_data_dir));
    status = RunDataset(file, registry, &rows);
    if (!status.ok()) return fail(status.WithPrefix(file.name));
  }
  std::printf("peak RSS %.1f MB\n", cairn::internal::PeakRssMegabytes());
  if (!FLAGS_json.empty()) {
    status = cairn::WriteFileAtomically(FLAGS_json, RowsAsJson(rows));
    if (!status.ok()) return fail(status);
  }
  return 0;
}
