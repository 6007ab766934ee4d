// cairn_bench_scale: how the batch solve's cost grows with the map. For each simulated world and
// size it optimizes the simulator's graph with Optimize's defaults (the initial guess chosen by
// InitialGuess::kAuto) and times, in the same process, one CHOLMOD supernodal factorization of
// the same normal equations under nested dissection: the yardstick for an iteration. Prints and
// writes (--json) per row: world, poses, edges, init_seconds, iterations, seconds_per_iteration
// (minimizer seconds per linear solve),
// factorization_seconds, total_seconds, chi2 before and after, converged, ate_rmse (against the
// simulator's ground truth, rigidly aligned), peak_rss_mb (the process's peak so far: run sizes
// in increasing order).
//
//   cairn_bench_scale [--worlds=manhattan,grid3d] [--poses=10000,100000] [--json=F]
#include <cstdio>
#include <string>
#include <vector>

#include <gflags/gflags.h>

#include "benchmarks/graph_ate.h"
#include "benchmarks/reference_factorization.h"
#include "cairn/cli/failure.h"
#include "cairn/cli/json_output.h"
#include "cairn/cli/list_flags.h"
#include "cairn/cli/markdown_table.h"
#include "cairn/cli/peak_memory.h"
#include "cairn/cli/startup.h"
#include "cairn/cli/timers.h"
#include "cairn/factors/builtin_factors.h"
#include "cairn/solvers/optimizer.h"
#include "cairn/toolkit/simulation.h"

DEFINE_string(worlds, "manhattan,grid3d", "comma-separated simulated worlds (cairn_simulate's)");
DEFINE_string(poses, "10000,100000", "comma-separated graph sizes, poses");
DEFINE_uint32(seed, 1, "simulation seed");
DEFINE_int32(max_iterations, 100, "solver iteration cap");
DEFINE_string(ordering, "auto",
              "the sparse Cholesky's order: auto (cairn's choice) or ceres (Ceres' AMD)");
DEFINE_string(json, "", "write the rows as a JSON array to this path");

namespace {

using cairn::cli::Json;

struct Row {
  std::string world;
  int poses = 0, edges = 0;
  cairn::OptimizerSummary summary;
  cairn::internal::ReferenceFactorization reference;
  double ate_rmse = 0.0;
  double peak_rss_mb = 0.0;
  // The minimizer's time per linear solve: one per iteration, accepted or not (the last one's
  // step is computed before the convergence test stops the loop).
  double SecondsPerIteration() const {
    return summary.linear_solves > 0 ? summary.minimizer_seconds / summary.linear_solves : 0.0;
  }
};

void to_json(Json& json, const Row& row) {
  json = {{"world", row.world},
          {"poses", row.poses},
          {"edges", row.edges},
          {"seed", FLAGS_seed},
          {"init", cairn::InitialGuessName(row.summary.initial_guess.used)},
          {"init_seconds", row.summary.initial_guess.seconds},
          {"ordering", row.summary.ordering},
          {"iterations", row.summary.iterations},
          {"linear_solves", row.summary.linear_solves},
          {"preprocessor_seconds", row.summary.preprocessor_seconds},
          {"seconds_per_iteration", row.SecondsPerIteration()},
          {"factorization_seconds", row.reference.seconds},
          {"factorization_gflop", row.reference.flops * 1e-9},
          {"total_seconds", row.summary.total_seconds},
          {"file_chi2", row.summary.initial_guess.estimates_chi2},
          {"initial_chi2", row.summary.initial_chi2},
          {"final_chi2", row.summary.final_chi2},
          {"converged", row.summary.converged},
          {"termination", row.summary.termination},
          {"ate_rmse", row.ate_rmse},
          {"peak_rss_mb", row.peak_rss_mb}};
}

void PrintRow(const Row& row) {
  std::printf(
      "| %s | %d | %d | %s %.3f | %s | %d | %.3f | %.3f | %.2f | %.3f | %.6g | %.10g | %s | %.4f | "
      "%.0f |\n",
      row.world.c_str(), row.poses, row.edges,
      cairn::InitialGuessName(row.summary.initial_guess.used), row.summary.initial_guess.seconds,
      row.summary.ordering.c_str(), row.summary.iterations, row.SecondsPerIteration(),
      row.reference.seconds,
      row.reference.seconds > 0 ? row.SecondsPerIteration() / row.reference.seconds : 0.0,
      row.summary.total_seconds, row.summary.initial_guess.estimates_chi2, row.summary.final_chi2,
      row.summary.termination.c_str(), row.ate_rmse, row.peak_rss_mb);
  std::fflush(stdout);
}

cairn::Status RunOne(const cairn::FactorRegistry& registry, const std::string& world, int poses,
                     Row* row) {
  cairn::SimulationOptions simulation;
  CAIRN_RETURN_IF_ERROR(cairn::ParseWorld(world, &simulation.world));
  simulation.pose_count = poses;
  simulation.seed = FLAGS_seed;
  cairn::PoseGraph graph(&registry), truth_graph(&registry);
  cairn::SimulatedGraph truth;
  CAIRN_RETURN_IF_ERROR(cairn::Simulate(simulation, &graph, &truth));
  CAIRN_RETURN_IF_ERROR(cairn::GroundTruthGraph(truth, &registry, &truth_graph));
  row->world = world;
  row->poses = static_cast<int>(graph.vertices().size());
  row->edges = static_cast<int>(graph.factors().size());
  cairn::OptimizerOptions options;  // the defaults: what a user gets
  options.max_iterations = FLAGS_max_iterations;
  CAIRN_RETURN_IF_ERROR(cairn::ParseOrdering(FLAGS_ordering, &options.ordering));
  CAIRN_RETURN_IF_ERROR(cairn::Optimize(&graph, options, &row->summary));
  CAIRN_RETURN_IF_ERROR(cairn::internal::TimeReferenceFactorization(graph, &row->reference));
  CAIRN_RETURN_IF_ERROR(cairn::internal::GraphAteRmse(graph, truth_graph,
                                                      cairn::AlignmentType::kSE3, &row->ate_rmse));
  row->peak_rss_mb = cairn::cli::PeakRssMegabytes();
  return cairn::Status::Ok();
}

}  // namespace

int main(int argc, char** argv) {
  cairn::cli::Start("batch solve cost against size: cairn_bench_scale [--worlds=...] [--poses=...]",
                    &argc, &argv);
  std::vector<int64_t> sizes;
  cairn::cli::ExitIfError(cairn::cli::ParseIntegerList("poses", FLAGS_poses, &sizes));
  cairn::FactorRegistry registry;
  cairn::cli::ExitIfError(cairn::RegisterBuiltinFactors(&registry));
  cairn::cli::PrintMarkdownHeader({"world", "poses", "edges", "init s", "ordering", "iterations",
                                   "s/iteration", "factorization s", "iteration/factorization",
                                   "total s", "file chi2", "final chi2", "termination", "ATE m",
                                   "peak RSS MB"});
  std::vector<Row> rows;
  for (const std::string& world : cairn::cli::SplitList(FLAGS_worlds)) {
    for (int64_t poses : sizes) {
      Row row;
      cairn::cli::ExitIfError(RunOne(registry, world, static_cast<int>(poses), &row));
      PrintRow(row);
      rows.push_back(row);
    }
  }
  cairn::cli::ExitIfError(cairn::cli::WriteJson(FLAGS_json, rows));
  return 0;
}
