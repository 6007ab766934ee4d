// cairn_bench_online: online mapping as the HOG-Man paper measures it (Grisetti et al., ICRA
// 2010, Table II). The dataset is replayed in vertex-id order, each new vertex with its factors to
// earlier vertices (online_replay.h), into the hierarchy manager (cairn/hierarchy), timing every
// step. After the replay it reports level 0's chi2 as the lazy hierarchy left it and after a final
// level-0 pass, against the batch optimum (chordal initialization + cairn::Optimize on the whole
// graph), and the trajectory difference (ATE after SE3 alignment) between the two. With
// --baseline the same replay runs through a full warm-started re-optimization of level 0 after
// every step (BaselineMapper), side by side in the same process.
//
//   cairn_bench_online --input=../shared/datasets/w10000.graph --baseline=true --json=w10000.json
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <limits>
#include <string>
#include <vector>

#include <gflags/gflags.h>
#include <glog/logging.h>

#include "benchmarks/hierarchy_mapper.h"
#include "benchmarks/online_replay.h"
#include "benchmarks/peak_memory.h"
#include "cairn/core/atomic_file.h"
#include "cairn/solvers/chordal_initialization.h"
#include "cairn/core/graph_io.h"
#include "cairn/toolkit/json_writer.h"
#include "cairn/toolkit/openmp_thread_limit.h"
#include "cairn/solvers/optimizer.h"
#include "cairn/toolkit/trajectory.h"
#include "cairn/toolkit/trajectory_evaluation.h"
#include "cairn/factors/builtin_factors.h"

DEFINE_string(input, "", "graph file (.g2o or TORO .graph); required");
DEFINE_string(format, "auto", "input format: auto (from the extension), g2o, toro");
DEFINE_bool(baseline, true,
            "also replay through the baseline: the whole level-0 graph re-optimized by Ceres after "
            "every step, warm-started (slow on large graphs)");
DEFINE_int32(max_steps, 0, "replay only the first N vertices (and the batch optimum of that sub-graph); 0: all");
DEFINE_int32(baseline_max_steps, 0,
             "the baseline replays only the first N of the replayed steps (0: all of them); the speed-up "
             "is then against the hierarchy's average over the same first N steps");
DEFINE_int32(baseline_max_iterations, 100, "the baseline's Ceres iterations per step at most");
DEFINE_int32(levels, cairn::HierarchyOptions().levels, "hierarchy levels including level 0");
DEFINE_int32(refine_max_seeds, cairn::HierarchyOptions().online_refine_max_seeds,
             "HierarchyOptions::online_refine_max_seeds: moved nodes refined per level per step (0: all)");
DEFINE_string(json, "", "write the results as one JSON object to this path");

namespace {

using cairn::internal::BaselineMapper;
using cairn::internal::HierarchyMapper;
using cairn::internal::ReplayStep;
using cairn::internal::StepTimes;

double SecondsSince(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

// The graph of the first `count` steps with the file's estimates.
cairn::Status GraphOfSteps(const std::vector<ReplayStep>& steps, int count, cairn::PoseGraph* graph) {
  for (int i = 0; i < count; ++i) CAIRN_RETURN_IF_ERROR(graph->AddVertex(steps[i].vertex));
  for (int i = 0; i < count; ++i) {
    for (const cairn::Factor& factor : steps[i].factors) CAIRN_RETURN_IF_ERROR(graph->AddFactor(factor));
  }
  return cairn::Status::Ok();
}

// ATE of `estimate` against `reference`: translational errors in metres after the rigid (SE3)
// alignment that fits them best, so the gauge does not count.
cairn::Status AteBetween(const cairn::PoseGraph& estimate, const cairn::PoseGraph& reference,
                         cairn::ErrorStatistics* statistics) {
  std::vector<cairn::PosePair> pairs;
  CAIRN_RETURN_IF_ERROR(cairn::AssociateById(cairn::TrajectoryFromGraph(estimate),
                                             cairn::TrajectoryFromGraph(reference), &pairs));
  cairn::AteResult ate;
  CAIRN_RETURN_IF_ERROR(cairn::ComputeAte(pairs, cairn::AlignmentType::kSE3, &ate));
  *statistics = ate.statistics;
  return cairn::Status::Ok();
}

std::string BaseName(const std::string& path) {
  const size_t slash = path.find_last_of('/');
  std::string name = slash == std::string::npos ? path : path.substr(slash + 1);
  const size_t dot = name.find_last_of('.');
  return dot == std::string::npos ? name : name.substr(0, dot);
}

int Fail(const cairn::Status& status) {
  std::fprintf(stderr, "cairn_bench_online: %s\n", status.message().c_str());
  return 1;
}

}  // namespace

int main(int argc, char** argv) {
  cairn::ReexecWithOpenMpThreadLimit(argv);
  gflags::SetUsageMessage("online replay through the hierarchy: cairn_bench_online --input=FILE");
  gflags::ParseCommandLineFlags(&argc, &argv, true);
  google::InitGoogleLogging(argv[0]);
  FLAGS_logtostderr = true;

  if (FLAGS_input.empty()) return Fail(cairn::Status::InvalidArgument("--input is required"));
  if (FLAGS_max_steps < 0) return Fail(cairn::Status::InvalidArgument("--max_steps must be >= 0"));
  if (FLAGS_baseline_max_steps < 0) return Fail(cairn::Status::InvalidArgument("--baseline_max_steps must be >= 0"));
  if (FLAGS_baseline_max_iterations < 1) {
    return Fail(cairn::Status::InvalidArgument("--baseline_max_iterations must be >= 1"));
  }
  cairn::FactorRegistry registry;
  cairn::Status status = cairn::RegisterBuiltinFactors(&registry);
  if (!status.ok()) return Fail(status);
  cairn::GraphFormat format;
  status = cairn::ParseGraphFormat(FLAGS_format, &format);
  cairn::PoseGraph file_graph(&registry);
  if (status.ok()) status = cairn::ReadGraph(FLAGS_input, format, cairn::ReadOptions(), &file_graph, nullptr);
  std::vector<ReplayStep> steps;
  if (status.ok()) status = cairn::internal::MakeReplaySteps(file_graph, &steps);
  if (!status.ok()) return Fail(status);
  if (steps.empty()) return Fail(cairn::Status::InvalidArgument(FLAGS_input + ": no vertices"));
  const int step_count = FLAGS_max_steps > 0 ? std::min<int>(FLAGS_max_steps, steps.size()) : steps.size();
  const std::string dataset = BaseName(FLAGS_input);

  // The batch optimum of the replayed graph.
  cairn::PoseGraph batch(&registry);
  status = GraphOfSteps(steps, step_count, &batch);
  int factor_count = batch.factors().size();
  auto start = std::chrono::steady_clock::now();
  if (status.ok()) status = cairn::InitializeChordal(&batch);
  cairn::OptimizerOptions batch_options;
  batch_options.max_iterations = 500;
  cairn::OptimizerSummary batch_summary;
  if (status.ok()) status = cairn::Optimize(&batch, batch_options, &batch_summary);
  if (!status.ok()) return Fail(status.WithPrefix("batch optimum"));
  const double batch_seconds = SecondsSince(start);
  std::printf("dataset                 %s (%d vertices, %d factors, %d steps replayed)\n", dataset.c_str(),
              static_cast<int>(steps.size()), factor_count, step_count);
  std::printf("batch optimum           chi2 %.10g (chordal + %s, %d iterations, %s, %.2f s)\n",
              batch_summary.final_chi2, cairn::AlgorithmName(batch_options.algorithm), batch_summary.iterations,
              batch_summary.termination.c_str(), batch_seconds);
  std::fflush(stdout);

  // The hierarchy, online.
  cairn::HierarchyOptions hierarchy_options;
  hierarchy_options.levels = FLAGS_levels;
  hierarchy_options.online_refine_max_seeds = FLAGS_refine_max_seeds;
  status = hierarchy_options.Validate();
  if (!status.ok()) return Fail(status.WithPrefix("--levels"));
  HierarchyMapper hierarchy(&registry, hierarchy_options);
  StepTimes times;
  StepTimes cpu_times;
  start = std::chrono::steady_clock::now();
  status = cairn::internal::RunReplay(steps, step_count, "hierarchy", &hierarchy, &times, &cpu_times);
  if (!status.ok()) return Fail(status.WithPrefix("hierarchy replay"));
  const double total_seconds = SecondsSince(start);
  cairn::PoseGraph online(&registry);
  double chi2_without = 0;
  status = hierarchy.Level0(&online);
  if (status.ok()) status = cairn::ComputeChi2(online, &chi2_without);
  cairn::ErrorStatistics ate_without;
  if (status.ok()) status = AteBetween(online, batch, &ate_without);
  if (!status.ok()) return Fail(status.WithPrefix("after the replay"));
  // The coarse structure: each coarse level's node poses against the batch optimum at their
  // representatives (a coarse node's id is its representative's); -1 with fewer than 3 nodes.
  // The nodes come from Groups/NodeEstimate: only the poses are needed, not level(k)'s factors.
  const cairn::PoseHierarchy& built = *hierarchy.hierarchy();
  std::vector<double> coarse_ate(built.num_levels(), -1.0);
  for (int k = 1; k < built.num_levels(); ++k) {
    cairn::PoseGraph nodes(&registry);
    for (const cairn::GroupMembership& membership : built.Groups(k - 1)) {
      const double* pose = built.NodeEstimate(k, membership.group);
      if (pose != nullptr && nodes.FindVertex(membership.group) == nullptr) {
        status = nodes.AddVertex(membership.group, steps[0].vertex.tag, pose);
        if (!status.ok()) return Fail(status.WithPrefix("level " + std::to_string(k)));
      }
    }
    cairn::ErrorStatistics statistics;
    if (nodes.vertices().size() >= 3 && AteBetween(nodes, batch, &statistics).ok()) coarse_ate[k] = statistics.rmse;
  }
  start = std::chrono::steady_clock::now();
  cairn::OptimizerSummary final_summary;
  status = hierarchy.FinalPass(batch_options, &final_summary);
  const double final_pass_seconds = SecondsSince(start);
  cairn::PoseGraph polished(&registry);
  double chi2_with = 0;
  if (status.ok()) status = hierarchy.Level0(&polished);
  if (status.ok()) status = cairn::ComputeChi2(polished, &chi2_with);
  cairn::ErrorStatistics ate_with;
  if (status.ok()) status = AteBetween(polished, batch, &ate_with);
  if (!status.ok()) return Fail(status.WithPrefix("final level-0 pass"));
  const double batch_chi2 = batch_summary.final_chi2;
  const cairn::internal::HierarchyUpdateTotals& totals = hierarchy.totals();
  std::printf("hierarchy               %s; over the replay: %d coarse edges recomputed, top level "
              "optimized %d times (%d GN iterations), %d groups moved (%d level-0 vertex moves)\n",
              hierarchy.Describe().c_str(), totals.coarse_edges_recomputed, totals.top_level_optimizations,
              totals.top_level_iterations, totals.groups_moved, totals.level0_vertices_moved);
  const cairn::HierarchyStepStats& slowest = totals.slowest;
  std::printf("hierarchy time by phase grouping+coarse edges %.2f s, top level %.2f s, propagation+refinement "
              "%.2f s; slowest update #%d: %.1f ms = %.1f + %.1f + %.1f ms (%d coarse edges, top level %s "
              "%d iterations, %d groups moved)\n",
              totals.grouping_seconds, totals.top_level_seconds, totals.propagation_seconds,
              totals.slowest_update, 1e3 * slowest.seconds, 1e3 * slowest.grouping_seconds,
              1e3 * slowest.top_level_seconds, 1e3 * slowest.propagation_seconds,
              slowest.coarse_edges_recomputed, slowest.top_level_optimized ? "optimized" : "not optimized,",
              slowest.top_level_iterations, slowest.groups_moved);
  std::printf("hierarchy step ms       avg %.3f  std %.3f  max %.3f  (%d steps, total %.2f s)\n", times.Average(),
              times.StandardDeviation(), times.Max(), times.count(), total_seconds);
  std::printf("hierarchy step CPU ms   avg %.3f  std %.3f  max %.3f  p99 %.3f  (thread CPU time, total %.2f s; "
              "wall p99 %.3f ms)\n",
              cpu_times.Average(), cpu_times.StandardDeviation(), cpu_times.Max(), cpu_times.Percentile(0.99),
              1e-3 * cpu_times.Total(), times.Percentile(0.99));
  std::printf("hierarchy step ms avg by tenth of the replay:");
  for (int tenth = 0; tenth < 10; ++tenth) {
    const int begin = times.count() * tenth / 10, end = times.count() * (tenth + 1) / 10;
    double sum = 0;
    for (int i = begin; i < end; ++i) sum += times.times()[i];
    std::printf(" %.2f", end > begin ? sum / (end - begin) : 0.0);
  }
  std::printf("\n");
  std::printf("level-0 chi2, no final  %.10g  (ratio to batch %.6f, ATE to batch rmse %.4g m, max %.4g m)\n",
              chi2_without, chi2_without / batch_chi2, ate_without.rmse, ate_without.max);
  for (size_t k = 1; k < coarse_ate.size(); ++k) {
    std::printf("level-%zu nodes vs batch  ATE rmse %.4g m (%d nodes, no final pass)\n", k, coarse_ate[k],
                hierarchy.hierarchy()->num_nodes(k));
  }
  std::printf("level-0 chi2, final     %.10g  (relative to batch %+.3g, ATE to batch rmse %.3g m; pass %.2f s, %d iterations)\n",
              chi2_with, (chi2_with - batch_chi2) / batch_chi2, ate_with.rmse, final_pass_seconds,
              final_summary.iterations);
  std::fflush(stdout);

  StepTimes baseline_times;
  double baseline_seconds = 0, baseline_chi2 = 0;
  int baseline_iterations = 0;
  const int baseline_steps =
      FLAGS_baseline_max_steps > 0 ? std::min(FLAGS_baseline_max_steps, step_count) : step_count;
  // The hierarchy's average over the steps the baseline replays, the like-for-like comparison.
  double hierarchy_avg_over_baseline_steps = 0;
  for (int i = 0; i < baseline_steps; ++i) hierarchy_avg_over_baseline_steps += times.times()[i];
  hierarchy_avg_over_baseline_steps /= baseline_steps;
  if (FLAGS_baseline) {
    cairn::internal::BaselineOptions baseline_options;
    baseline_options.max_iterations = FLAGS_baseline_max_iterations;
    BaselineMapper baseline(&registry, baseline_options);
    start = std::chrono::steady_clock::now();
    status = cairn::internal::RunReplay(steps, baseline_steps, "baseline", &baseline, &baseline_times);
    if (!status.ok()) return Fail(status.WithPrefix("baseline replay"));
    baseline_seconds = SecondsSince(start);
    baseline_iterations = baseline.total_iterations();
    cairn::PoseGraph baseline_graph(&registry);
    status = baseline.ToGraph(&baseline_graph);
    if (status.ok()) status = cairn::ComputeChi2(baseline_graph, &baseline_chi2);
    if (!status.ok()) return Fail(status.WithPrefix("baseline"));
    std::printf("baseline step ms        avg %.3f  std %.3f  max %.3f  (%d steps, total %.2f s, %d Ceres iterations, "
                "final chi2 %.10g)\n",
                baseline_times.Average(), baseline_times.StandardDeviation(), baseline_times.Max(),
                baseline_steps, baseline_seconds, baseline_iterations, baseline_chi2);
    std::printf("speed-up (avg step)     %.1fx (hierarchy avg over the same %d steps %.3f ms)\n",
                baseline_times.Average() / hierarchy_avg_over_baseline_steps, baseline_steps,
                hierarchy_avg_over_baseline_steps);
  }
  const double peak_mb = cairn::internal::PeakRssMegabytes();
  std::printf("peak RSS                %.1f MB\n", peak_mb);
  std::printf("| %s | %d | %.2f / %.2f / %.1f | %.2f | %.6g | %.6g | %.6g | %.4f | %.3g |", dataset.c_str(),
              step_count, times.Average(), times.StandardDeviation(), times.Max(), total_seconds, chi2_without,
              chi2_with, batch_chi2, chi2_without / batch_chi2, ate_without.rmse);
  if (FLAGS_baseline) {
    std::printf(" %.1f / %.1f | %.0fx |\n", baseline_times.Average(), baseline_times.Max(),
                baseline_times.Average() / hierarchy_avg_over_baseline_steps);
  } else {
    std::printf(" - | - |\n");
  }

  if (!FLAGS_json.empty()) {
    cairn::JsonObject json;
    json.Add("dataset", dataset)
        .Add("input", FLAGS_input)
        .Add("vertices", static_cast<int>(steps.size()))
        .Add("factors", factor_count)
        .Add("steps", step_count)
        .Add("avg_step_ms", times.Average())
        .Add("std_step_ms", times.StandardDeviation())
        .Add("max_step_ms", times.Max())
        .Add("total_seconds", total_seconds)
        .Add("avg_step_cpu_ms", cpu_times.Average())
        .Add("std_step_cpu_ms", cpu_times.StandardDeviation())
        .Add("max_step_cpu_ms", cpu_times.Max())
        .Add("p99_step_ms", times.Percentile(0.99))
        .Add("p99_step_cpu_ms", cpu_times.Percentile(0.99))
        .Add("chi2_without_final_pass", chi2_without)
        .Add("chi2_with_final_pass", chi2_with)
        .Add("batch_chi2", batch_chi2)
        .Add("chi2_ratio_without_final_pass", chi2_without / batch_chi2)
        .Add("relative_chi2_with_final_pass", (chi2_with - batch_chi2) / batch_chi2)
        .Add("ate_rmse_without_final_pass", ate_without.rmse)
        .Add("ate_max_without_final_pass", ate_without.max)
        .Add("ate_rmse_with_final_pass", ate_with.rmse);
    for (size_t k = 1; k < coarse_ate.size(); ++k) {
      json.Add("ate_rmse_level" + std::to_string(k) + "_without_final_pass", coarse_ate[k]);
    }
    json
        .Add("final_pass_seconds", final_pass_seconds)
        .Add("batch_seconds", batch_seconds)
        .Add("batch_iterations", batch_summary.iterations)
        .Add("final_pass_iterations", final_summary.iterations)
        .Add("hierarchy", hierarchy.Describe())
        .Add("coarse_edges_recomputed", totals.coarse_edges_recomputed)
        .Add("top_level_optimizations", totals.top_level_optimizations)
        .Add("groups_moved", totals.groups_moved)
        .Add("level0_vertex_moves", totals.level0_vertices_moved)
        .Add("baseline", FLAGS_baseline);
    if (FLAGS_baseline) {
      json.Add("baseline_avg_step_ms", baseline_times.Average())
          .Add("baseline_std_step_ms", baseline_times.StandardDeviation())
          .Add("baseline_max_step_ms", baseline_times.Max())
          .Add("baseline_steps", baseline_steps)
          .Add("hierarchy_avg_step_ms_over_baseline_steps", hierarchy_avg_over_baseline_steps)
          .Add("speedup_avg_step", baseline_times.Average() / hierarchy_avg_over_baseline_steps)
          .Add("baseline_total_seconds", baseline_seconds)
          .Add("baseline_iterations", baseline_iterations)
          .Add("baseline_final_chi2", baseline_chi2);
    } else {
      // Keys always present so readers need no special case; null means "not run".
      json.Add("baseline_avg_step_ms", std::numeric_limits<double>::quiet_NaN())
          .Add("baseline_max_step_ms", std::numeric_limits<double>::quiet_NaN());
    }
    json.Add("peak_rss_mb", peak_mb);
    status = cairn::WriteFileAtomically(FLAGS_json, json.ToString() + "\n");
    if (!status.ok()) return Fail(status);
  }
  return 0;
}
