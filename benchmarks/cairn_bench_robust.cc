// cairn_bench_robust: robust methods against planted wrong loop closures. For each dataset,
// outlier fraction and seed it plants random loop closures (PlantOutlierLoopClosures: wrong
// closures between random pose pairs) into the file's graph and solves it with each method:
// a robust kernel on the loop closures (none, huber, cauchy, tukey, dcs; from the file's guess),
// graduated non-convexity (gnc_tls, gnc_gm; from the odometry alone), consistency (the closures'
// pairwise check alone, then one solve of those it finds supported), auto (the check, then the
// map's tests: OptimizeRejectingInconsistent) or online (the graph replayed in id order through
// the incremental API, each loop closure judged on arrival by OnlineClosureGate). Each row reports
// the trajectory error against the outlier-free optimum (ATE after SE3 alignment), the precision
// and recall of the loop closures the method keeps (a kernel keeps a closure whose final weight
// rho'(chi2) is above one half; GNC, consistency and auto, those they do not reject; online, those
// the gate accepted), its time and the plain solve's time of the outlier-free graph in the same run
// (online: the whole replay's, against the outlier-free graph's replay without the gate, and both
// per step).
// --json writes the rows.
//
//   cairn_bench_robust --data_dir=../shared/datasets --datasets=intel,manhattan
//       --outlier_fractions=0.1,0.3,0.5 --methods=none,dcs,gnc_tls --seeds=3 --json=robust.json
//
// Outlier fraction f: outliers / (outliers + true loop closures), so f = 0.5 plants as many
// wrong closures as the file has true ones. --outlier_kinds: random (independent closures
// between random pose pairs) and group (perceptual aliasing: groups of 5-10 closures between
// consecutive poses at two random places, mutually consistent; OutlierOptions::min_group).
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include <ceres/loss_function.h>
#include <gflags/gflags.h>

#include "benchmarks/graph_ate.h"
#include "benchmarks/incremental_mapper.h"
#include "benchmarks/online_replay.h"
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
#include "cairn/solvers/consistent_optimization.h"
#include "cairn/solvers/graduated_non_convexity.h"
#include "cairn/solvers/online_closure_gate.h"
#include "cairn/solvers/optimizer.h"
#include "cairn/toolkit/simulation.h"

DEFINE_string(data_dir, "", "directory of the datasets; required");
DEFINE_string(datasets, "intel,manhattan", "comma-separated base names");
DEFINE_string(outlier_fractions, "0.1,0.3,0.5",
              "outliers / (outliers + true loop closures), each in [0, 1)");
DEFINE_string(outlier_kinds, "random", "kinds of planted outliers: random, group");
DEFINE_string(methods, "none,dcs,cauchy,gnc_tls,gnc_gm",
              "robust kernels on the loop closures (none, huber, cauchy, tukey, dcs), GNC "
              "(gnc_tls, gnc_gm), consistency (the pairwise check alone, then one solve of the "
              "closures it finds supported), auto (the check, then the map's tests) or online "
              "(an id-order replay through the incremental API, closures gated on arrival)");
DEFINE_double(width, 1.0, "kernel width in whitened-error units (robust_kernel.h)");
DEFINE_double(reach, 10.0, "outlier translations uniform within this many metres per axis");
DEFINE_int32(consistency_window, cairn::ConsistencyOptions().window,
             "auto and consistency: closures compared when their ends lie within this many "
             "odometry steps");
DEFINE_int32(consistency_support, cairn::ConsistencyOptions().min_support,
             "auto and consistency: a closure is supported when consistent with this many others");
DEFINE_double(admit_probability, cairn::ConsistentOptimizationOptions().admit_probability,
              "auto: the chi2 rule's quantile");
DEFINE_double(map_probability, cairn::ConsistentOptimizationOptions().map_probability,
              "auto: the gate's quantile");
DEFINE_double(gate_max_leverage, cairn::ClosureGateOptions().max_leverage,
              "online: a closure that fits the map is accepted alone up to this leverage");
DEFINE_int32(gate_support_window, cairn::ClosureGateOptions().support_window,
             "online: closures support each other when their ends lie within this many ids");
DEFINE_int32(gate_max_rechecks, cairn::ClosureGateOptions().max_rechecks,
             "online: a deferred closure is rejected after this many re-judgements");
DEFINE_bool(gate_unit_variance, cairn::ClosureGateOptions().use_unit_variance,
            "online: judge with distances over the map's variance of unit weight");
DEFINE_uint32(seeds, 1, "outlier seeds 1..N, one row each");
DEFINE_string(json, "", "write the rows as a JSON array to this path");

namespace {

// One row: a method on the dataset with a fraction of planted outliers of one seed.
struct Row {
  std::string dataset;
  std::string method;
  double outlier_fraction = 0;
  std::string outlier_kind;
  unsigned seed = 0;
  int outliers = 0;
  double ate_to_outlier_free_m = 0;
  double inlier_precision = 0;  // of the closures the method keeps: the true ones among them
  double inlier_recall = 0;     // of the true closures: those it keeps
  int iterations = 0;
  double seconds = 0;        // the method's solve, its guess included (online: the replay)
  double plain_seconds = 0;  // the outlier-free graph's solve, same run (online: its replay)
  // online: per replay step, wall and thread CPU, with the gate and (plain) without it on the
  // outlier-free graph; 0 for the batch methods.
  double avg_step_ms = 0;
  double avg_step_cpu_ms = 0;
  double plain_avg_step_ms = 0;
  double plain_avg_step_cpu_ms = 0;
  // online: the replay without the gate on the outlier-free graph, its ATE to the (batch)
  // outlier-free optimum: how far the online map itself ends from it.
  double plain_ate_to_outlier_free_m = 0;
  double final_chi2 = 0;   // the true factors' chi2 at the method's result
  double plain_chi2 = 0;   // the outlier-free optimum's
  bool converged = false;  // the method's solve and the outlier-free one
};
CAIRN_CLI_JSON_FIELDS(Row, dataset, method, outlier_fraction, outlier_kind, seed, outliers,
                      ate_to_outlier_free_m, inlier_precision, inlier_recall, iterations, seconds,
                      plain_seconds, avg_step_ms, avg_step_cpu_ms, plain_avg_step_ms,
                      plain_avg_step_cpu_ms, plain_ate_to_outlier_free_m, final_chi2, plain_chi2,
                      converged)

// A replay through the incremental API (online), with or without the closure gate.
struct OnlineRun {
  cairn::internal::StepTimes wall;
  cairn::internal::StepTimes cpu;
  double seconds = 0;
  int iterations = 0;
  bool converged = false;  // every step's Updates (all of a gated step's)
  std::vector<bool> kept;  // by factor of the replayed graph: trusted, or accepted by the gate
};

bool IsLoopClosure(const cairn::Factor& factor) {
  return cairn::IsBinaryFactor(factor) &&
         cairn::ClassifyEdge(factor) == cairn::EdgeKind::kLoopClosure;
}

double SecondsSince(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

// A kernel's weight rho'(chi2) for each loop closure at the result (1 without a kernel).
cairn::Status KernelWeights(const cairn::PoseGraph& graph, std::vector<double>* weights) {
  std::vector<double> chi2;
  CAIRN_RETURN_IF_ERROR(cairn::ComputeFactorChi2s(graph, &chi2));
  weights->assign(graph.factors().size(), 1.0);
  for (size_t f = 0; f < graph.factors().size(); ++f) {
    const std::unique_ptr<ceres::LossFunction> loss =
        cairn::MakeLossFunction(graph.factors()[f].robust);
    if (loss == nullptr) continue;
    double rho[3];
    loss->Evaluate(chi2[f], rho);
    (*weights)[f] = rho[1];
  }
  return cairn::Status::Ok();
}

// Replays `graph` in id order; its estimates become the replay's final ones.
cairn::Status ReplayOnline(bool gated, cairn::PoseGraph* graph, OnlineRun* run) {
  std::vector<cairn::internal::ReplayStep> steps;
  CAIRN_RETURN_IF_ERROR(cairn::internal::MakeReplaySteps(*graph, &steps));
  cairn::ClosureGateOptions gate;
  gate.max_leverage = FLAGS_gate_max_leverage;
  gate.support_window = FLAGS_gate_support_window;
  gate.max_rechecks = FLAGS_gate_max_rechecks;
  gate.use_unit_variance = FLAGS_gate_unit_variance;
  cairn::internal::IncrementalMapper mapper(&graph->registry(), cairn::IncrementalOptions(),
                                            cairn::UpdateBudget(), gated ? &gate : nullptr);
  const auto start = std::chrono::steady_clock::now();
  CAIRN_RETURN_IF_ERROR(cairn::internal::RunReplay(steps, 0, gated ? "online" : "online plain",
                                                   &mapper, &run->wall, &run->cpu));
  run->seconds = SecondsSince(start);
  run->iterations = mapper.totals().iterations;
  run->converged = mapper.totals().converged == mapper.totals().updates;
  run->kept.assign(graph->factors().size(), true);
  if (mapper.gate() != nullptr) {
    for (size_t t = 0; t < mapper.offered_factors().size(); ++t) {
      run->kept[mapper.offered_factors()[t]] =
          mapper.gate()->closures()[t].verdict == cairn::ClosureVerdict::kAccepted;
    }
  }
  for (const cairn::Vertex& vertex : graph->vertices()) {
    const double* estimate = mapper.Estimate(vertex.id);
    if (estimate == nullptr)
      return cairn::Status::Internal("online: vertex " + std::to_string(vertex.id) + " not mapped");
    CAIRN_RETURN_IF_ERROR(graph->SetEstimate(vertex.id, estimate));
  }
  return cairn::Status::Ok();
}

// Solves `graph` (with outliers) by `method`; which factors it keeps at the end (GNC: its kept
// closures; a kernel: final weight above one half).
cairn::Status Solve(const std::string& method, cairn::PoseGraph* graph, int* iterations,
                    bool* converged, std::vector<bool>* kept) {
  if (method == "auto" || method == "consistency") {
    cairn::ConsistentOptimizationSummary summary;
    cairn::ConsistentOptimizationOptions options;
    options.pairwise_only = method == "consistency";
    options.consistency.window = FLAGS_consistency_window;
    options.consistency.min_support = FLAGS_consistency_support;
    options.admit_probability = FLAGS_admit_probability;
    options.map_probability = FLAGS_map_probability;
    CAIRN_RETURN_IF_ERROR(cairn::OptimizeRejectingInconsistent(graph, options, &summary));

    *iterations = summary.iterations;
    *converged = summary.converged;
    kept->assign(graph->factors().size(), true);
    for (size_t f : summary.rejected) (*kept)[f] = false;
    return cairn::Status::Ok();
  }
  if (method.rfind("gnc_", 0) == 0) {
    cairn::GncOptions options;
    CAIRN_RETURN_IF_ERROR(cairn::ParseGncLoss(method.substr(4), &options.loss));
    cairn::GncSummary summary;
    CAIRN_RETURN_IF_ERROR(cairn::OptimizeGnc(graph, options, &summary));
    *iterations = summary.iterations;
    *converged = summary.converged;
    kept->assign(graph->factors().size(), true);
    for (size_t f : summary.rejected) (*kept)[f] = false;
    return cairn::Status::Ok();
  }
  cairn::RobustKernel kernel;
  CAIRN_RETURN_IF_ERROR(cairn::ParseRobustKernelType(method, &kernel.type));
  kernel.width = FLAGS_width;
  CAIRN_RETURN_IF_ERROR(cairn::SetLoopClosureRobustKernels(kernel, graph, nullptr));
  cairn::OptimizerSummary summary;
  CAIRN_RETURN_IF_ERROR(cairn::Optimize(graph, cairn::OptimizerOptions::FromEstimates(), &summary));
  *iterations = summary.iterations;
  *converged = summary.converged;
  std::vector<double> weights;
  CAIRN_RETURN_IF_ERROR(KernelWeights(*graph, &weights));
  kept->resize(weights.size());
  for (size_t f = 0; f < weights.size(); ++f) (*kept)[f] = weights[f] > 0.5;
  return cairn::Status::Ok();
}

// Prints the row in the table, flushed so that a long run shows its progress.
void PrintRow(const Row& row) {
  std::printf(
      "| %s | %s | %.2f | %s | %u | %d | %.4g | %.4f | %.4f | %d | %.3f | %.3f | %.3f | %.3f | "
      "%.3g |\n",
      row.dataset.c_str(), row.method.c_str(), row.outlier_fraction, row.outlier_kind.c_str(),
      row.seed, row.outliers, row.ate_to_outlier_free_m, row.inlier_precision, row.inlier_recall,
      row.iterations, row.seconds, row.plain_seconds, row.avg_step_cpu_ms,
      row.plain_avg_step_cpu_ms, (row.final_chi2 - row.plain_chi2) / row.plain_chi2);
  std::fflush(stdout);
}

// The chi2 of the factors of `graph` that are not in `outliers` (sorted).
cairn::Status TrueFactorsChi2(const cairn::PoseGraph& graph, const std::vector<size_t>& outliers,
                              double* chi2) {
  std::vector<double> chi2s;
  CAIRN_RETURN_IF_ERROR(cairn::ComputeFactorChi2s(graph, &chi2s));
  *chi2 = 0.0;
  for (size_t f = 0; f < chi2s.size(); ++f) {
    if (!std::binary_search(outliers.begin(), outliers.end(), f)) *chi2 += chi2s[f];
  }
  return cairn::Status::Ok();
}

// Every kind, fraction, seed and method on `original`, one row each.
cairn::Status RunDataset(const std::string& name, const std::vector<std::string>& kinds,
                         const std::vector<double>& fractions, const cairn::PoseGraph& original,
                         std::vector<Row>* rows) {
  cairn::PoseGraph reference = original;
  cairn::OptimizerSummary summary;
  const auto plain_start = std::chrono::steady_clock::now();
  CAIRN_RETURN_IF_ERROR(cairn::Optimize(&reference, cairn::OptimizerOptions(), &summary));
  const double plain_seconds = SecondsSince(plain_start);
  const bool plain_converged = summary.converged;
  const double plain_chi2 = summary.final_chi2;
  const int loops = static_cast<int>(
      std::count_if(original.factors().begin(), original.factors().end(), IsLoopClosure));
  const std::vector<std::string> methods = cairn::cli::SplitList(FLAGS_methods);
  OnlineRun plain_online;
  double plain_online_ate = 0.0;
  if (std::find(methods.begin(), methods.end(), "online") != methods.end()) {
    cairn::PoseGraph replayed = original;
    CAIRN_RETURN_IF_ERROR(ReplayOnline(/*gated=*/false, &replayed, &plain_online));
    CAIRN_RETURN_IF_ERROR(cairn::internal::GraphAteRmse(
        replayed, reference, cairn::AlignmentType::kSE3, &plain_online_ate));
  }
  for (const std::string& kind : kinds) {
    for (const double fraction : fractions) {
      for (unsigned seed = 1; seed <= FLAGS_seeds; ++seed) {
        cairn::OutlierOptions planting;
        planting.count = std::llround(loops * fraction / (1.0 - fraction));
        planting.reach = FLAGS_reach;
        planting.seed = seed;
        if (kind == "group") {
          planting.min_group = 5;
          planting.max_group = 10;
        }
        cairn::PoseGraph corrupted = original;
        std::vector<size_t> outliers;
        CAIRN_RETURN_IF_ERROR(cairn::PlantOutlierLoopClosures(planting, &corrupted, &outliers));
        for (const std::string& method : methods) {
          cairn::PoseGraph graph = corrupted;
          Row row;
          row.dataset = name;
          row.method = method;
          row.outlier_fraction = fraction;
          row.outlier_kind = kind;
          row.seed = seed;
          row.outliers = static_cast<int>(outliers.size());
          row.plain_seconds = plain_seconds;
          row.plain_chi2 = plain_chi2;
          std::vector<bool> kept_factors;
          if (method == "online") {
            OnlineRun run;
            CAIRN_RETURN_IF_ERROR(ReplayOnline(/*gated=*/true, &graph, &run));
            kept_factors = run.kept;
            row.iterations = run.iterations;
            row.converged = run.converged && plain_online.converged;
            row.seconds = run.seconds;
            row.plain_seconds = plain_online.seconds;
            row.avg_step_ms = run.wall.Average();
            row.avg_step_cpu_ms = run.cpu.Average();
            row.plain_avg_step_ms = plain_online.wall.Average();
            row.plain_avg_step_cpu_ms = plain_online.cpu.Average();
            row.plain_ate_to_outlier_free_m = plain_online_ate;
          } else {
            const auto start = std::chrono::steady_clock::now();
            CAIRN_RETURN_IF_ERROR(
                Solve(method, &graph, &row.iterations, &row.converged, &kept_factors));
            row.converged = row.converged && plain_converged;
            row.seconds = SecondsSince(start);
          }
          int kept = 0, kept_true = 0;
          for (size_t f = 0; f < graph.factors().size(); ++f) {
            if (!IsLoopClosure(graph.factors()[f]) || !kept_factors[f]) continue;
            ++kept;
            kept_true += !std::binary_search(outliers.begin(), outliers.end(), f);
          }
          row.inlier_precision = kept > 0 ? static_cast<double>(kept_true) / kept : 0.0;
          row.inlier_recall = loops > 0 ? static_cast<double>(kept_true) / loops : 1.0;
          CAIRN_RETURN_IF_ERROR(cairn::internal::GraphAteRmse(
              graph, reference, cairn::AlignmentType::kSE3, &row.ate_to_outlier_free_m));
          CAIRN_RETURN_IF_ERROR(TrueFactorsChi2(graph, outliers, &row.final_chi2));
          PrintRow(row);
          rows->push_back(row);
        }
      }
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
  cairn::cli::Start("robust methods against planted outliers: cairn_bench_robust --data_dir=DIR",
                    &argc, &argv, cairn::cli::OpenMp::kLimitThreads, {"data_dir"});
  std::vector<double> fractions;
  cairn::cli::ExitIfError(ParseFractions(&fractions));
  const std::vector<std::string> kinds = cairn::cli::SplitList(FLAGS_outlier_kinds);
  for (const std::string& kind : kinds) {
    if (kind != "random" && kind != "group") {
      cairn::cli::ExitIfError(cairn::Status::InvalidArgument("--outlier_kinds: '" + kind +
                                                             "' is not a kind (random, group)"));
    }
  }
  cairn::FactorRegistry registry;
  cairn::cli::ExitIfError(cairn::RegisterBuiltinFactors(&registry));
  cairn::cli::PrintMarkdownHeader({"dataset", "method", "outlier fraction", "kind", "seed",
                                   "outliers", "ATE to outlier-free optimum (m)", "precision",
                                   "recall", "iterations", "seconds", "plain seconds",
                                   "CPU ms/step", "plain CPU ms/step", "chi2 vs plain"});
  std::vector<Row> rows;
  cairn::cli::ExitIfError(cairn::cli::ForEachDataset(
      FLAGS_data_dir, FLAGS_datasets, registry,
      [&](const cairn::cli::DatasetFile& file, const cairn::PoseGraph& graph) {
        return RunDataset(file.name, kinds, fractions, graph, &rows);
      }));
  std::printf("peak RSS %.1f MB\n", cairn::cli::PeakRssMegabytes());
  cairn::cli::ExitIfError(cairn::cli::WriteJson(FLAGS_json, rows));
  return 0;
}
