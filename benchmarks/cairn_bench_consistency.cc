// cairn_bench_consistency: HOG-Man's Table I (Grisetti et al., ICRA 2010). For each dataset the
// hierarchy is built over the whole graph (PoseHierarchy::Build: vertices in id order, top level
// optimized, corrections propagated), and for every coarse node of each coarse level its marginal
// covariance from the sparse coarse graph alone is compared with its representative's marginal in
// the full, optimized level-0 problem (PoseHierarchy::ComputeConsistencyReport): the probability
// mass of the full marginal outside the coarse 3-sigma ellipsoid (the coarse map overconfident)
// and the fraction of the coarse 3-sigma ellipsoid outside the full one (too conservative),
// averaged over the nodes, next to the paper's numbers. Each side's marginals are linearized at
// its own optimum (the report optimizes copies of level 0 and of the coarse level). With
// --final_pass the table is measured again after PoseHierarchy::OptimizeLevel0 (level 0 at the
// optimum, coarse factors recomputed from it; --summarize_optimum picks how, see
// HierarchyOptions::final_pass_summarizes_optimum).
//
//   cairn_bench_consistency --data_dir=../shared/datasets
//       --datasets=intel,w10000,parking-garage,sphere_mednoise --json=consistency.json
#include <algorithm>
#include <cstdio>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include <gflags/gflags.h>

#include "cairn/cli/datasets.h"
#include "cairn/cli/failure.h"
#include "cairn/cli/json_output.h"
#include "cairn/cli/list_flags.h"
#include "cairn/cli/markdown_table.h"
#include "cairn/cli/peak_memory.h"
#include "cairn/cli/startup.h"
#include "cairn/cli/timers.h"
#include "cairn/factors/builtin_factors.h"
#include "cairn/hierarchy/hierarchy.h"
#include "cairn/hierarchy/hierarchy_options.h"
#include "cairn/solvers/optimizer.h"

DEFINE_string(data_dir, "", "directory of the datasets; required");
DEFINE_string(datasets, "intel,w10000,parking-garage,sphere_mednoise",
              "comma-separated base names");
DEFINE_int32(levels, cairn::HierarchyOptions().levels, "hierarchy levels including level 0");
DEFINE_int32(samples, cairn::HierarchyOptions().consistency_samples,
             "Monte Carlo samples per node");
DEFINE_string(json, "", "write the rows as a JSON array to this path");
DEFINE_int32(build_rounds, cairn::HierarchyOptions().build_rounds, "PoseHierarchy::Build rounds");
DEFINE_bool(final_pass, true,
            "also measure after the final level-0 pass (PoseHierarchy::OptimizeLevel0)");
DEFINE_bool(
    summarize_optimum, cairn::HierarchyOptions().final_pass_summarizes_optimum,
    "the final pass linearizes coarse factors at the optimum (false: HOG-Man's union iterations)");

namespace {

using cairn::cli::Json;

// HOG-Man's Table I: mass of the full marginal outside the coarse 3-sigma ellipse / of the coarse
// ellipse outside the full one, percent.
struct PaperRow {
  const char* name;
  double full_outside_coarse, coarse_outside_full;
};
const std::map<std::string, PaperRow>& PaperTable() {
  static const auto* table = new std::map<std::string, PaperRow>{
      {"intel", {"Intel", 0.10, 10.18}},
      {"w10000", {"W-10000", 2.53, 24.05}},
      {"parking-garage", {"Stanford garage", 0.01, 7.88}},
      {"sphere_mednoise", {"sphere", 2.75, 10.21}},
      {"sphere2500", {"sphere", 2.75, 10.21}},
  };
  return *table;
}

// One row: a coarse level's nodes against their representatives in the full problem.
struct Row {
  std::string dataset;
  std::string stage;  // "build" (after PoseHierarchy::Build) or "final" (after OptimizeLevel0)
  int level = 0, nodes = 0, compared_nodes = 0;
  double full_mass_outside_coarse = 0, coarse_volume_outside_full = 0;  // means, fractions
  double max_full_mass_outside_coarse = 0;
  double full_chi2 = 0, coarse_chi2_at_estimate = 0, coarse_chi2 = 0, seconds = 0;
  bool converged = false;  // the report's optimizations (ConsistencyReport::converged)
};
CAIRN_CLI_JSON_FIELDS(Row, dataset, stage, level, nodes, compared_nodes, full_mass_outside_coarse,
                      coarse_volume_outside_full, max_full_mass_outside_coarse, full_chi2,
                      coarse_chi2_at_estimate, coarse_chi2, seconds, converged)

// The rows as JSON, with the paper's numbers (fractions) beside the datasets of its Table I.
Json RowsJson(const std::vector<Row>& rows) {
  Json json = rows;
  for (Json& row : json) {
    const auto paper = PaperTable().find(row["dataset"].get<std::string>());
    if (paper == PaperTable().end()) continue;
    row["paper_full_mass_outside_coarse"] = paper->second.full_outside_coarse / 100;
    row["paper_coarse_volume_outside_full"] = paper->second.coarse_outside_full / 100;
  }
  return json;
}

cairn::Status ReportLevels(const std::string& name, const char* stage,
                           const cairn::PoseHierarchy& hierarchy, std::vector<Row>* rows) {
  for (int level = 1; level < hierarchy.num_levels(); ++level) {
    const cairn::cli::WallTimer timer;
    cairn::ConsistencyReport report;
    CAIRN_RETURN_IF_ERROR(hierarchy.ComputeConsistencyReport(
        level, cairn::OptimizerOptions::FromEstimates(), &report));
    Row row;
    row.dataset = name;
    row.stage = stage;
    row.level = level;
    row.nodes = hierarchy.num_nodes(level);
    row.compared_nodes = static_cast<int>(report.entries.size());
    row.full_mass_outside_coarse = report.mean_full_mass_outside_coarse;
    row.coarse_volume_outside_full = report.mean_coarse_volume_outside_full;
    for (const cairn::ConsistencyEntry& entry : report.entries) {
      row.max_full_mass_outside_coarse =
          std::max(row.max_full_mass_outside_coarse, entry.full_mass_outside_coarse);
    }
    row.full_chi2 = report.full_chi2;
    row.coarse_chi2_at_estimate = report.coarse_chi2_at_estimate;
    row.coarse_chi2 = report.coarse_chi2;
    row.converged = report.converged;
    row.seconds = timer.Seconds();
    const auto paper = PaperTable().find(name);
    char paper_text[96] = "-";
    if (paper != PaperTable().end()) {
      std::snprintf(paper_text, sizeof(paper_text), "%.2f%% / %.2f%% (%s)",
                    paper->second.full_outside_coarse, paper->second.coarse_outside_full,
                    paper->second.name);
    }
    std::printf(
        "| %s | %s | %d | %d | %.10g | %.6g -> %.6g | %.2f%% | %.2f%% | %.2f%% | %s | %.1f |\n",
        row.dataset.c_str(), stage, level, row.nodes, row.full_chi2, row.coarse_chi2_at_estimate,
        row.coarse_chi2, 100 * row.full_mass_outside_coarse, 100 * row.coarse_volume_outside_full,
        100 * row.max_full_mass_outside_coarse, paper_text, row.seconds);
    std::fflush(stdout);
    rows->push_back(row);
  }
  return cairn::Status::Ok();
}

cairn::Status RunDataset(const std::string& name, const cairn::PoseGraph& graph,
                         std::vector<Row>* rows) {
  if (graph.vertices().empty()) return cairn::Status::InvalidArgument("no vertices");
  cairn::HierarchyOptions options;
  options.levels = FLAGS_levels;
  options.consistency_samples = FLAGS_samples;
  options.final_pass_summarizes_optimum = FLAGS_summarize_optimum;
  options.build_rounds = FLAGS_build_rounds;
  CAIRN_RETURN_IF_ERROR(options.Validate());
  std::unique_ptr<cairn::PoseHierarchy> hierarchy;
  cairn::VertexKind kind;
  CAIRN_RETURN_IF_ERROR(cairn::PoseKindOf(graph.vertices().front(), "the hierarchy", &kind));
  CAIRN_RETURN_IF_ERROR(cairn::PoseHierarchy::Create(options, kind, &graph.registry(), &hierarchy));
  cairn::HierarchyStepStats stats;
  CAIRN_RETURN_IF_ERROR(hierarchy->Build(graph, &stats));
  std::printf("%s: Build %.2f s (%d rounds)\n", name.c_str(), stats.seconds, options.build_rounds);
  CAIRN_RETURN_IF_ERROR(ReportLevels(name, "build", *hierarchy, rows));
  if (!FLAGS_final_pass) return cairn::Status::Ok();
  CAIRN_RETURN_IF_ERROR(
      hierarchy->OptimizeLevel0(cairn::OptimizerOptions::FromEstimates(), nullptr));
  return ReportLevels(name, "final", *hierarchy, rows);
}

}  // namespace

int main(int argc, char** argv) {
  cairn::cli::Start(
      "coarse vs full marginals (HOG-Man Table I): cairn_bench_consistency --data_dir=DIR", &argc,
      &argv, cairn::cli::OpenMp::kLimitThreads, {"data_dir"});
  cairn::FactorRegistry registry;
  cairn::cli::ExitIfError(cairn::RegisterBuiltinFactors(&registry));
  cairn::cli::PrintMarkdownHeader(
      {"dataset", "stage", "level", "nodes", "full chi2", "coarse chi2 (estimate -> optimum)",
       "full marginal outside coarse 3-sigma (mean)", "coarse 3-sigma outside full (mean)",
       "full outside coarse (max node)", "paper Table I", "s"});
  std::vector<Row> rows;
  cairn::cli::ExitIfError(cairn::cli::ForEachDataset(
      FLAGS_data_dir, FLAGS_datasets, registry,
      [&](const cairn::cli::DatasetFile& file, const cairn::PoseGraph& graph) {
        return RunDataset(file.name, graph, &rows);
      }));
  std::printf("peak RSS %.1f MB\n", cairn::cli::PeakRssMegabytes());
  cairn::cli::ExitIfError(cairn::cli::WriteJson(FLAGS_json, RowsJson(rows)));
  return 0;
}
