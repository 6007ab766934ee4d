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
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <string>
#include <vector>

#include <gflags/gflags.h>

#include "benchmarks/graph_ate.h"
#include "benchmarks/hierarchy_mapper.h"
#include "benchmarks/incremental_mapper.h"
#include "benchmarks/online_replay.h"
#include "cairn/cli/failure.h"
#include "cairn/cli/json_output.h"
#include "cairn/cli/list_flags.h"
#include "cairn/cli/peak_memory.h"
#include "cairn/cli/startup.h"
#include "cairn/cli/timers.h"
#include "cairn/core/graph_io.h"
#include "cairn/factors/builtin_factors.h"
#include "cairn/solvers/chordal_initialization.h"
#include "cairn/solvers/incremental_optimizer.h"
#include "cairn/solvers/optimizer.h"

DEFINE_string(input, "", "graph file (.g2o or TORO .graph); required");
DEFINE_string(format, "auto", "input format: auto (from the extension), g2o, toro");
DEFINE_bool(baseline, true,
            "also replay through the baseline: the whole level-0 graph re-optimized by Ceres after "
            "every step, warm-started (slow on large graphs)");
DEFINE_int32(max_steps, 0,
             "replay only the first N vertices (and the batch optimum of that sub-graph); 0: all");
DEFINE_int32(
    baseline_max_steps, 0,
    "the baseline replays only the first N of the replayed steps (0: all of them); the speed-up is "
    "then against the hierarchy's average over the same first N steps");
DEFINE_int32(baseline_max_iterations, 100, "the baseline's Ceres iterations per step at most");
DEFINE_int32(levels, cairn::HierarchyOptions().levels, "hierarchy levels including level 0");
DEFINE_int32(
    refine_max_seeds, cairn::HierarchyOptions().online_refine_max_seeds,
    "HierarchyOptions::online_refine_max_seeds: moved nodes refined per level per step (0: all)");
DEFINE_bool(
    incremental_top_level, cairn::HierarchyOptions().incremental_top_level,
    "HierarchyOptions::incremental_top_level: the online top level kept by the exact "
    "incremental optimizer (false: Gauss-Newton on the whole top level when its chi2 rose)");
DEFINE_double(top_level_relinearize_threshold,
              cairn::HierarchyOptions().top_level_relinearize_threshold,
              "HierarchyOptions::top_level_relinearize_threshold (metres / radians)");
DEFINE_double(coarse_factor_change, cairn::HierarchyOptions().coarse_factor_change,
              "HierarchyOptions::coarse_factor_change (nats)");
DEFINE_int32(top_level_iterations, cairn::HierarchyOptions().top_level_iterations,
             "HierarchyOptions::top_level_iterations");
DEFINE_double(propagation_translation, cairn::HierarchyOptions().propagation_translation,
              "HierarchyOptions::propagation_translation (metres)");
DEFINE_double(propagation_rotation, cairn::HierarchyOptions().propagation_rotation,
              "HierarchyOptions::propagation_rotation (radians)");
DEFINE_int32(online_refine_radius, cairn::HierarchyOptions().online_refine_radius,
             "HierarchyOptions::online_refine_radius (hops)");
DEFINE_int32(online_refine_iterations, cairn::HierarchyOptions().online_refine_iterations,
             "HierarchyOptions::online_refine_iterations");
DEFINE_int32(refine_moved_from_level, cairn::HierarchyOptions().refine_moved_from_level,
             "HierarchyOptions::refine_moved_from_level");
DEFINE_bool(
    incremental, true,
    "also replay through the exact incremental API (IncrementalOptimizer, one Update per "
    "step) and compare it with the batch optimum of the graph so far at --incremental_checks "
    "steps");
DEFINE_double(relinearize_threshold, cairn::IncrementalOptions().relinearize_threshold,
              "IncrementalOptions::relinearize_threshold (metres / radians)");
DEFINE_double(refactorize_fraction, cairn::IncrementalOptions().refactorize_fraction,
              "IncrementalOptions::refactorize_fraction");
DEFINE_double(refresh_fill_ratio, cairn::IncrementalOptions().refresh_fill_ratio,
              "IncrementalOptions::refresh_fill_ratio");
DEFINE_bool(shorten_runaway_steps, cairn::IncrementalOptions().shorten_runaway_steps,
            "IncrementalOptions::shorten_runaway_steps");
DEFINE_int32(incremental_checks, 10,
             "steps, evenly spaced and the last one included, where the incremental estimate's "
             "chi2 is compared with the batch optimum of the graph up to that step");
DEFINE_string(json, "", "write the results as one JSON object to this path");

namespace {

using cairn::Status;
using cairn::cli::Json;
using cairn::internal::BaselineMapper;
using cairn::internal::HierarchyMapper;
using cairn::internal::ReplayStep;
using cairn::internal::StepTimes;

// The flags' values that no parser checks.
Status ValidateFlags() {
  if (FLAGS_max_steps < 0) return Status::InvalidArgument("--max_steps must be >= 0");
  if (FLAGS_baseline_max_steps < 0)
    return Status::InvalidArgument("--baseline_max_steps must be >= 0");
  if (FLAGS_incremental_checks < 0)
    return Status::InvalidArgument("--incremental_checks must be >= 0");
  cairn::IncrementalOptions incremental;
  incremental.relinearize_threshold = FLAGS_relinearize_threshold;
  incremental.refactorize_fraction = FLAGS_refactorize_fraction;
  incremental.refresh_fill_ratio = FLAGS_refresh_fill_ratio;
  CAIRN_RETURN_IF_ERROR(incremental.Validate().WithPrefix(
      "--relinearize_threshold / --refactorize_fraction / --refresh_fill_ratio"));
  if (FLAGS_baseline_max_iterations < 1) {
    return Status::InvalidArgument("--baseline_max_iterations must be >= 1");
  }
  return Status::Ok();
}

// --input as replay steps.
Status LoadSteps(const cairn::FactorRegistry& registry, std::vector<ReplayStep>* steps) {
  cairn::GraphFormat format;
  CAIRN_RETURN_IF_ERROR(cairn::ParseGraphFormat(FLAGS_format, &format));
  cairn::PoseGraph file_graph(&registry);
  CAIRN_RETURN_IF_ERROR(
      cairn::ReadGraph(FLAGS_input, format, cairn::ReadOptions(), &file_graph, nullptr));
  CAIRN_RETURN_IF_ERROR(cairn::internal::MakeReplaySteps(file_graph, steps));
  if (steps->empty()) return Status::InvalidArgument(FLAGS_input + ": no vertices");
  return Status::Ok();
}

// ATE of `estimate` against `reference`: translational errors in metres after the rigid (SE3)
// alignment that fits them best, so the gauge does not count.
Status AteBetween(const cairn::PoseGraph& estimate, const cairn::PoseGraph& reference,
                  cairn::ErrorStatistics* statistics) {
  cairn::AteResult ate;
  CAIRN_RETURN_IF_ERROR(
      cairn::internal::GraphAte(estimate, reference, cairn::AlignmentType::kSE3, &ate));
  *statistics = ate.statistics;
  return Status::Ok();
}

// The batch optimum of the replayed steps' graph: chordal initialization, then cairn::Optimize.
struct Batch {
  cairn::OptimizerOptions options = cairn::OptimizerOptions::FromEstimates();
  cairn::OptimizerSummary summary;
  int factors = 0;
  double seconds = 0;  // initialization and optimization
};

Status OptimizeBatch(const std::vector<ReplayStep>& steps, int count, cairn::PoseGraph* graph,
                     Batch* batch) {
  for (int i = 0; i < count; ++i) CAIRN_RETURN_IF_ERROR(graph->AddVertex(steps[i].vertex));
  for (int i = 0; i < count; ++i) {
    for (const cairn::Factor& factor : steps[i].factors)
      CAIRN_RETURN_IF_ERROR(graph->AddFactor(factor));
  }
  batch->factors = static_cast<int>(graph->factors().size());
  const cairn::cli::WallTimer timer;
  CAIRN_RETURN_IF_ERROR(cairn::InitializeChordal(graph));
  batch->options.max_iterations = 500;
  CAIRN_RETURN_IF_ERROR(cairn::Optimize(graph, batch->options, &batch->summary));
  batch->seconds = timer.Seconds();
  return Status::Ok();
}

// The hierarchy's replay, and level 0 before and after its final pass against the batch optimum.
struct HierarchyRun {
  StepTimes times, cpu_times;  // per step, wall and thread CPU
  double seconds = 0;          // the whole replay
  std::string description;     // HierarchyMapper::Describe
  cairn::internal::HierarchyUpdateTotals totals;
  std::vector<int> nodes;  // per level
  double chi2_without = 0, chi2_with = 0;
  cairn::ErrorStatistics ate_without, ate_with;
  // Each coarse level's node poses against the batch optimum at their representatives (a coarse
  // node's id is its representative's), before the final pass; -1 with fewer than 3 nodes.
  std::vector<double> coarse_ate;
  cairn::OptimizerSummary final_summary;
  double final_pass_seconds = 0;
};

Status RunHierarchy(const cairn::HierarchyOptions& options, const std::vector<ReplayStep>& steps,
                    int count, const cairn::PoseGraph& batch,
                    const cairn::OptimizerOptions& final_options, HierarchyRun* run) {
  const cairn::FactorRegistry& registry = batch.registry();
  HierarchyMapper hierarchy(&registry, options);
  cairn::cli::WallTimer timer;
  CAIRN_RETURN_IF_ERROR(cairn::internal::RunReplay(steps, count, "hierarchy", &hierarchy,
                                                   &run->times, &run->cpu_times)
                            .WithPrefix("hierarchy replay"));
  run->seconds = timer.Seconds();
  cairn::PoseGraph online(&registry);
  Status status = hierarchy.Graph(&online);
  if (status.ok()) status = cairn::ComputeChi2(online, &run->chi2_without);
  if (status.ok()) status = AteBetween(online, batch, &run->ate_without);
  CAIRN_RETURN_IF_ERROR(status.WithPrefix("after the replay"));
  // The nodes come from Groups/NodeEstimate: only the poses are needed, not level(k)'s factors.
  const cairn::PoseHierarchy& built = *hierarchy.hierarchy();
  run->coarse_ate.assign(built.num_levels(), -1.0);
  for (int k = 1; k < built.num_levels(); ++k) {
    cairn::PoseGraph nodes(&registry);
    for (const cairn::GroupMembership& membership : built.Groups(k - 1)) {
      const double* pose = built.NodeEstimate(k, membership.group);
      if (pose != nullptr && nodes.FindVertex(membership.group) == nullptr) {
        CAIRN_RETURN_IF_ERROR(nodes.AddVertex(membership.group, steps[0].vertex.tag, pose)
                                  .WithPrefix("level " + std::to_string(k)));
      }
    }
    cairn::ErrorStatistics statistics;
    if (nodes.vertices().size() >= 3 && AteBetween(nodes, batch, &statistics).ok())
      run->coarse_ate[k] = statistics.rmse;
  }
  timer.Restart();
  status = hierarchy.FinalPass(final_options, &run->final_summary);
  run->final_pass_seconds = timer.Seconds();
  for (int k = 0; k < built.num_levels(); ++k) run->nodes.push_back(built.num_nodes(k));
  run->description = hierarchy.Describe();
  run->totals = hierarchy.totals();
  cairn::PoseGraph polished(&registry);
  if (status.ok()) status = hierarchy.Graph(&polished);
  if (status.ok()) status = cairn::ComputeChi2(polished, &run->chi2_with);
  if (status.ok()) status = AteBetween(polished, batch, &run->ate_with);
  return status.WithPrefix("final level-0 pass");
}

// Average of `times` by tenth of the replay.
std::vector<double> AverageByTenth(const StepTimes& times) {
  std::vector<double> averages;
  for (int tenth = 0; tenth < 10; ++tenth) {
    const int begin = times.count() * tenth / 10, end = times.count() * (tenth + 1) / 10;
    double sum = 0;
    for (int i = begin; i < end; ++i) sum += times.times()[i];
    averages.push_back(end > begin ? sum / (end - begin) : 0.0);
  }
  return averages;
}

// Loop closures (binary factors between non-consecutive ids) arriving per step, by tenth of the
// replay of its first `count` steps: the data's own growth beside the per-step times.
std::vector<double> LoopClosuresByTenth(const std::vector<ReplayStep>& steps, int count) {
  std::vector<double> averages;
  for (int tenth = 0; tenth < 10; ++tenth) {
    const int begin = count * tenth / 10, end = count * (tenth + 1) / 10;
    int closures = 0;
    for (int i = begin; i < end; ++i) {
      for (const cairn::Factor& factor : steps[i].factors) {
        closures += cairn::IsBinaryFactor(factor) &&
                    cairn::ClassifyEdge(factor) == cairn::EdgeKind::kLoopClosure;
      }
    }
    averages.push_back(end > begin ? static_cast<double>(closures) / (end - begin) : 0.0);
  }
  return averages;
}

void PrintHierarchy(const HierarchyRun& run, double batch_chi2) {
  const cairn::internal::HierarchyUpdateTotals& totals = run.totals;
  std::printf(
      "hierarchy               %s; over the replay: %d coarse edges recomputed, top level "
      "optimized %d times (%d GN iterations), %d groups moved (%d level-0 vertex moves)\n",
      run.description.c_str(), totals.sum.coarse_edges_recomputed, totals.top_level_optimizations,
      totals.sum.top_level_iterations, totals.sum.groups_moved, totals.sum.level0_vertices_moved);
  const cairn::HierarchyStepStats& slowest = totals.slowest;
  std::printf(
      "hierarchy time by phase grouping+coarse edges %.2f s, top level %.2f s, "
      "propagation+refinement %.2f s; slowest update #%d: %.1f ms = %.1f + %.1f + %.1f ms (%d "
      "coarse edges, top level %s %d iterations, %d groups moved)\n",
      totals.sum.grouping_seconds, totals.sum.top_level_seconds, totals.sum.propagation_seconds,
      totals.slowest_update, 1e3 * slowest.seconds, 1e3 * slowest.grouping_seconds,
      1e3 * slowest.top_level_seconds, 1e3 * slowest.propagation_seconds,
      slowest.coarse_edges_recomputed, slowest.top_level_optimized ? "optimized" : "not optimized,",
      slowest.top_level_iterations, slowest.groups_moved);
  const StepTimes& times = run.times;
  const StepTimes& cpu_times = run.cpu_times;
  std::printf("hierarchy step ms       avg %.3f  std %.3f  max %.3f  (%d steps, total %.2f s)\n",
              times.Average(), times.StandardDeviation(), times.Max(), times.count(), run.seconds);
  std::printf(
      "hierarchy step CPU ms   avg %.3f  std %.3f  max %.3f  p99 %.3f  (thread CPU time, total "
      "%.2f s; wall p99 %.3f ms)\n",
      cpu_times.Average(), cpu_times.StandardDeviation(), cpu_times.Max(),
      cpu_times.Percentile(0.99), 1e-3 * cpu_times.Total(), times.Percentile(0.99));
  const auto print_by_tenth = [](const char* label, const StepTimes& steps) {
    std::printf("%s", label);
    for (double average : AverageByTenth(steps)) std::printf(" %.2f", average);
    std::printf("\n");
  };
  print_by_tenth("hierarchy step ms avg by tenth of the replay:", times);
  print_by_tenth("  grouping+coarse edges:", totals.grouping_ms);
  print_by_tenth("  top level:            ", totals.top_level_ms);
  print_by_tenth("  propagation+refinement:", totals.propagation_ms);
  print_by_tenth("per step by tenth: coarse edges recomputed", totals.coarse_edges);
  print_by_tenth("  groups moved:", totals.groups_moved);
  print_by_tenth("  level-0 vertices refined:", totals.refined_vertices);
  std::printf(
      "level-0 chi2, no final  %.10g  (ratio to batch %.6f, ATE to batch rmse %.4g m, max %.4g m)"
      "\n",
      run.chi2_without, run.chi2_without / batch_chi2, run.ate_without.rmse, run.ate_without.max);
  for (size_t k = 1; k < run.coarse_ate.size(); ++k) {
    std::printf("level-%zu nodes vs batch  ATE rmse %.4g m (%d nodes, no final pass)\n", k,
                run.coarse_ate[k], run.nodes[k]);
  }
  std::printf(
      "level-0 chi2, final     %.10g  (relative to batch %+.3g, ATE to batch rmse %.3g m; pass "
      "%.2f s, %d iterations)\n",
      run.chi2_with, (run.chi2_with - batch_chi2) / batch_chi2, run.ate_with.rmse,
      run.final_pass_seconds, run.final_summary.iterations);
  std::fflush(stdout);
}

// The incremental API's replay, checked against the batch optimum of the graph so far.
struct IncrementalCheck {
  int step = 0;
  bool converged = false;
  double chi2 = 0, batch_chi2 = 0;
};
struct IncrementalRun {
  StepTimes times, cpu_times;
  double seconds = 0, chi2 = 0;
  cairn::internal::IncrementalTotals totals;
  int refactorizations = 0;
  std::vector<IncrementalCheck> checks;
};

Status RunIncremental(const std::vector<ReplayStep>& steps, int count,
                      const cairn::FactorRegistry& registry, IncrementalRun* run) {
  cairn::IncrementalOptions options;
  options.relinearize_threshold = FLAGS_relinearize_threshold;
  options.refactorize_fraction = FLAGS_refactorize_fraction;
  options.refresh_fill_ratio = FLAGS_refresh_fill_ratio;
  options.shorten_runaway_steps = FLAGS_shorten_runaway_steps;
  cairn::internal::IncrementalMapper mapper(&registry, options, cairn::UpdateBudget{});
  int last_converged = 0;
  const auto check = [&](int step) -> Status {
    const bool converged = mapper.totals().converged > last_converged;
    last_converged = mapper.totals().converged;
    const int checks = FLAGS_incremental_checks;
    if (checks == 0 || ((step + 1) % std::max(1, count / checks) != 0 && step + 1 != count))
      return Status::Ok();
    IncrementalCheck result;
    result.step = step;
    result.converged = converged;
    CAIRN_RETURN_IF_ERROR(mapper.optimizer().Chi2(&result.chi2));
    cairn::PoseGraph batch_graph(&registry);
    Batch batch;
    CAIRN_RETURN_IF_ERROR(OptimizeBatch(steps, step + 1, &batch_graph, &batch));
    result.batch_chi2 = batch.summary.final_chi2;
    run->checks.push_back(result);
    return Status::Ok();
  };
  const cairn::cli::WallTimer timer;
  CAIRN_RETURN_IF_ERROR(cairn::internal::RunReplay(steps, count, "incremental", &mapper,
                                                   &run->times, &run->cpu_times, check)
                            .WithPrefix("incremental replay"));
  run->seconds = timer.Seconds();
  run->totals = mapper.totals();
  run->refactorizations = mapper.optimizer().refactorizations();
  return mapper.optimizer().Chi2(&run->chi2).WithPrefix("incremental");
}

// chi2's difference to the batch optimum's, relative to it (to 1 when it is below 1: a graph
// without loops has chi2 0 at both).
double RelativeToBatch(double chi2, double batch_chi2) {
  return (chi2 - batch_chi2) / std::max(batch_chi2, 1.0);
}

double WorstCheck(const IncrementalRun& run) {
  double worst = 0.0;
  for (const IncrementalCheck& check : run.checks) {
    if (check.converged)
      worst = std::max(worst, std::abs(RelativeToBatch(check.chi2, check.batch_chi2)));
  }
  return worst;
}

void PrintIncremental(const IncrementalRun& run, double batch_chi2) {
  const cairn::internal::IncrementalTotals& totals = run.totals;
  std::printf(
      "incremental             %d updates (%d converged), %d GN iterations, %d variables / %d "
      "factors relinearized (%d re-eliminations), %d full factorizations, %d steps shortened\n",
      totals.updates, totals.converged, totals.iterations, totals.relinearized_variables,
      totals.relinearized_factors, totals.reeliminations, run.refactorizations,
      totals.shortened_steps);
  std::printf("incremental step ms     avg %.3f  std %.3f  max %.3f  p99 %.3f  (total %.2f s)\n",
              run.times.Average(), run.times.StandardDeviation(), run.times.Max(),
              run.times.Percentile(0.99), run.seconds);
  std::printf("incremental step CPU ms avg %.3f  max %.3f  p99 %.3f\n", run.cpu_times.Average(),
              run.cpu_times.Max(), run.cpu_times.Percentile(0.99));
  std::printf("incremental step ms avg by tenth of the replay:");
  for (double average : AverageByTenth(run.times)) std::printf(" %.2f", average);
  std::printf("\n");
  for (const IncrementalCheck& check : run.checks) {
    std::printf("incremental check       step %d: chi2 %.10g, batch %.10g, relative %+.3g%s\n",
                check.step, check.chi2, check.batch_chi2,
                RelativeToBatch(check.chi2, check.batch_chi2),
                check.converged ? "" : " (update did not converge)");
  }
  std::printf("incremental final chi2  %.10g (relative to batch %+.3g)\n", run.chi2,
              (run.chi2 - batch_chi2) / batch_chi2);
  std::fflush(stdout);
}

// The baseline's replay of the first `steps` steps (--baseline_max_steps).
struct BaselineRun {
  int steps = 0;
  StepTimes times;
  double seconds = 0, chi2 = 0;
  int iterations = 0;  // Ceres', summed over the steps
  // The hierarchy's average step over the same steps, the like-for-like comparison.
  double hierarchy_average_ms = 0;
};

Status RunBaseline(const std::vector<ReplayStep>& steps, const cairn::FactorRegistry& registry,
                   BaselineRun* run) {
  cairn::internal::BaselineOptions options;
  options.max_iterations = FLAGS_baseline_max_iterations;
  BaselineMapper baseline(&registry, options);
  const cairn::cli::WallTimer timer;
  CAIRN_RETURN_IF_ERROR(
      cairn::internal::RunReplay(steps, run->steps, "baseline", &baseline, &run->times)
          .WithPrefix("baseline replay"));
  run->seconds = timer.Seconds();
  run->iterations = baseline.total_iterations();
  cairn::PoseGraph graph(&registry);
  Status status = baseline.Graph(&graph);
  if (status.ok()) status = cairn::ComputeChi2(graph, &run->chi2);
  return status.WithPrefix("baseline");
}

void PrintBaseline(const BaselineRun& run) {
  std::printf(
      "baseline step ms        avg %.3f  std %.3f  max %.3f  (%d steps, total %.2f s, %d Ceres "
      "iterations, final chi2 %.10g)\n",
      run.times.Average(), run.times.StandardDeviation(), run.times.Max(), run.steps, run.seconds,
      run.iterations, run.chi2);
  std::printf("speed-up (avg step)     %.1fx (hierarchy avg over the same %d steps %.3f ms)\n",
              run.times.Average() / run.hierarchy_average_ms, run.steps, run.hierarchy_average_ms);
}

// The whole run as one JSON object.
Json ResultJson(const std::string& dataset, int vertices, int steps, const Batch& batch,
                const HierarchyRun& hierarchy, const IncrementalRun& incremental,
                const BaselineRun& baseline, const std::vector<double>& closures_by_tenth,
                double peak_mb) {
  const double batch_chi2 = batch.summary.final_chi2;
  const StepTimes& times = hierarchy.times;
  const StepTimes& cpu_times = hierarchy.cpu_times;
  Json json = {{"dataset", dataset},
               {"input", FLAGS_input},
               {"vertices", vertices},
               {"factors", batch.factors},
               {"steps", steps},
               {"avg_step_ms", times.Average()},
               {"std_step_ms", times.StandardDeviation()},
               {"max_step_ms", times.Max()},
               {"total_seconds", hierarchy.seconds},
               {"avg_step_cpu_ms", cpu_times.Average()},
               {"std_step_cpu_ms", cpu_times.StandardDeviation()},
               {"max_step_cpu_ms", cpu_times.Max()},
               {"p99_step_ms", times.Percentile(0.99)},
               {"p99_step_cpu_ms", cpu_times.Percentile(0.99)},
               {"avg_step_ms_by_tenth", AverageByTenth(times)},
               {"avg_step_cpu_ms_by_tenth", AverageByTenth(cpu_times)},
               {"loop_closures_per_step_by_tenth", closures_by_tenth},
               {"chi2_without_final_pass", hierarchy.chi2_without},
               {"chi2_with_final_pass", hierarchy.chi2_with},
               {"batch_chi2", batch_chi2},
               {"chi2_ratio_without_final_pass", hierarchy.chi2_without / batch_chi2},
               {"relative_chi2_with_final_pass", (hierarchy.chi2_with - batch_chi2) / batch_chi2},
               {"ate_rmse_without_final_pass", hierarchy.ate_without.rmse},
               {"ate_max_without_final_pass", hierarchy.ate_without.max},
               {"ate_rmse_with_final_pass", hierarchy.ate_with.rmse}};
  for (size_t k = 1; k < hierarchy.coarse_ate.size(); ++k) {
    json["ate_rmse_level" + std::to_string(k) + "_without_final_pass"] = hierarchy.coarse_ate[k];
  }
  const cairn::internal::HierarchyUpdateTotals& totals = hierarchy.totals;
  json.update({{"final_pass_seconds", hierarchy.final_pass_seconds},
               {"batch_seconds", batch.seconds},
               {"batch_iterations", batch.summary.iterations},
               // The batch optimum and the final pass; online steps stop early by design.
               {"converged", batch.summary.converged && hierarchy.final_summary.converged},
               {"final_pass_iterations", hierarchy.final_summary.iterations},
               {"hierarchy", hierarchy.description},
               {"coarse_edges_recomputed", totals.sum.coarse_edges_recomputed},
               {"top_level_optimizations", totals.top_level_optimizations},
               {"groups_moved", totals.sum.groups_moved},
               {"level0_vertex_moves", totals.sum.level0_vertices_moved},
               {"baseline", FLAGS_baseline}});
  if (FLAGS_baseline) {
    json.update({{"baseline_avg_step_ms", baseline.times.Average()},
                 {"baseline_std_step_ms", baseline.times.StandardDeviation()},
                 {"baseline_max_step_ms", baseline.times.Max()},
                 {"baseline_steps", baseline.steps},
                 {"hierarchy_avg_step_ms_over_baseline_steps", baseline.hierarchy_average_ms},
                 {"speedup_avg_step", baseline.times.Average() / baseline.hierarchy_average_ms},
                 {"baseline_total_seconds", baseline.seconds},
                 {"baseline_iterations", baseline.iterations},
                 {"baseline_final_chi2", baseline.chi2}});
  } else {
    // Keys always present so readers need no special case; null means "not run".
    json["baseline_avg_step_ms"] = nullptr;
    json["baseline_max_step_ms"] = nullptr;
  }
  json["incremental"] = FLAGS_incremental;
  if (FLAGS_incremental) {
    Json checks = Json::array();
    for (const IncrementalCheck& check : incremental.checks) {
      checks.push_back({{"step", check.step},
                        {"converged", check.converged},
                        {"chi2", check.chi2},
                        {"batch_chi2", check.batch_chi2}});
    }
    json.update({{"incremental_avg_step_ms", incremental.times.Average()},
                 {"incremental_std_step_ms", incremental.times.StandardDeviation()},
                 {"incremental_max_step_ms", incremental.times.Max()},
                 {"incremental_p99_step_ms", incremental.times.Percentile(0.99)},
                 {"incremental_avg_step_cpu_ms", incremental.cpu_times.Average()},
                 {"incremental_avg_step_ms_by_tenth", AverageByTenth(incremental.times)},
                 {"incremental_avg_step_cpu_ms_by_tenth", AverageByTenth(incremental.cpu_times)},
                 {"incremental_total_seconds", incremental.seconds},
                 {"incremental_final_chi2", incremental.chi2},
                 {"incremental_relinearize_threshold", FLAGS_relinearize_threshold},
                 {"incremental_updates_converged", incremental.totals.converged},
                 {"incremental_iterations", incremental.totals.iterations},
                 {"incremental_refactorizations", incremental.refactorizations},
                 {"incremental_reeliminations", incremental.totals.reeliminations},
                 {"incremental_shortened_steps", incremental.totals.shortened_steps},
                 {"incremental_checks", checks},
                 {"incremental_worst_relative_chi2_converged", WorstCheck(incremental)}});
    if (FLAGS_baseline) {
      double average = 0;
      for (int i = 0; i < baseline.steps; ++i) average += incremental.times.times()[i];
      average /= baseline.steps;
      json["incremental_avg_step_ms_over_baseline_steps"] = average;
      json["baseline_over_incremental_avg_step"] = baseline.times.Average() / average;
    }
  }
  json["peak_rss_mb"] = peak_mb;
  return json;
}

}  // namespace

int main(int argc, char** argv) {
  cairn::cli::Start("online replay through the hierarchy: cairn_bench_online --input=FILE", &argc,
                    &argv, cairn::cli::OpenMp::kLimitThreads, {"input"});
  cairn::cli::ExitIfError(ValidateFlags());
  cairn::HierarchyOptions hierarchy_options;
  hierarchy_options.levels = FLAGS_levels;
  hierarchy_options.online_refine_max_seeds = FLAGS_refine_max_seeds;
  hierarchy_options.incremental_top_level = FLAGS_incremental_top_level;
  hierarchy_options.top_level_relinearize_threshold = FLAGS_top_level_relinearize_threshold;
  hierarchy_options.coarse_factor_change = FLAGS_coarse_factor_change;
  hierarchy_options.top_level_iterations = FLAGS_top_level_iterations;
  hierarchy_options.propagation_translation = FLAGS_propagation_translation;
  hierarchy_options.propagation_rotation = FLAGS_propagation_rotation;
  hierarchy_options.refine_moved_from_level = FLAGS_refine_moved_from_level;
  hierarchy_options.online_refine_radius = FLAGS_online_refine_radius;
  hierarchy_options.online_refine_iterations = FLAGS_online_refine_iterations;
  cairn::cli::ExitIfError(hierarchy_options.Validate().WithPrefix("hierarchy flags"));
  cairn::FactorRegistry registry;
  cairn::cli::ExitIfError(cairn::RegisterBuiltinFactors(&registry));
  std::vector<ReplayStep> steps;
  cairn::cli::ExitIfError(LoadSteps(registry, &steps));
  const int step_count =
      FLAGS_max_steps > 0 ? std::min<int>(FLAGS_max_steps, steps.size()) : steps.size();
  const std::string dataset = std::filesystem::path(FLAGS_input).stem().string();

  cairn::PoseGraph batch_graph(&registry);
  Batch batch;
  cairn::cli::ExitIfError(
      OptimizeBatch(steps, step_count, &batch_graph, &batch).WithPrefix("batch optimum"));
  std::printf("dataset                 %s (%d vertices, %d factors, %d steps replayed)\n",
              dataset.c_str(), static_cast<int>(steps.size()), batch.factors, step_count);
  std::printf("batch optimum           chi2 %.10g (chordal + %s, %d iterations, %s, %.2f s)\n",
              batch.summary.final_chi2, cairn::AlgorithmName(batch.options.algorithm),
              batch.summary.iterations, batch.summary.termination.c_str(), batch.seconds);
  const std::vector<double> closures_by_tenth = LoopClosuresByTenth(steps, step_count);
  std::printf("loop closures per step by tenth of the replay:");
  for (double average : closures_by_tenth) std::printf(" %.2f", average);
  std::printf("\n");
  std::fflush(stdout);

  HierarchyRun hierarchy;
  cairn::cli::ExitIfError(
      RunHierarchy(hierarchy_options, steps, step_count, batch_graph, batch.options, &hierarchy));
  PrintHierarchy(hierarchy, batch.summary.final_chi2);

  IncrementalRun incremental;
  if (FLAGS_incremental) {
    cairn::cli::ExitIfError(RunIncremental(steps, step_count, registry, &incremental));
    PrintIncremental(incremental, batch.summary.final_chi2);
  }

  BaselineRun baseline;
  baseline.steps =
      FLAGS_baseline_max_steps > 0 ? std::min(FLAGS_baseline_max_steps, step_count) : step_count;
  for (int i = 0; i < baseline.steps; ++i)
    baseline.hierarchy_average_ms += hierarchy.times.times()[i];
  baseline.hierarchy_average_ms /= baseline.steps;
  if (FLAGS_baseline) {
    cairn::cli::ExitIfError(RunBaseline(steps, registry, &baseline));
    PrintBaseline(baseline);
    if (FLAGS_incremental) {
      double average = 0;
      for (int i = 0; i < baseline.steps; ++i) average += incremental.times.times()[i];
      std::printf("baseline / incremental  %.1fx (avg step over the same %d steps)\n",
                  baseline.times.Average() * baseline.steps / average, baseline.steps);
    }
  }
  const double peak_mb = cairn::cli::PeakRssMegabytes();
  std::printf("peak RSS                %.1f MB\n", peak_mb);
  const StepTimes& times = hierarchy.times;
  const double batch_chi2 = batch.summary.final_chi2;
  std::printf("| %s | %d | %.2f / %.2f / %.1f | %.2f | %.6g | %.6g | %.6g | %.4f | %.3g |",
              dataset.c_str(), step_count, times.Average(), times.StandardDeviation(), times.Max(),
              hierarchy.seconds, hierarchy.chi2_without, hierarchy.chi2_with, batch_chi2,
              hierarchy.chi2_without / batch_chi2, hierarchy.ate_without.rmse);
  if (FLAGS_baseline) {
    std::printf(" %.1f / %.1f | %.0fx |\n", baseline.times.Average(), baseline.times.Max(),
                baseline.times.Average() / baseline.hierarchy_average_ms);
  } else {
    std::printf(" - | - |\n");
  }
  cairn::cli::ExitIfError(cairn::cli::WriteJson(
      FLAGS_json, ResultJson(dataset, static_cast<int>(steps.size()), step_count, batch, hierarchy,
                             incremental, baseline, closures_by_tenth, peak_mb)));
  return 0;
}
