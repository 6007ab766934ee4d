// cairn_bench_init: how the initial guess decides where a local solver ends. For each rotation
// noise level it simulates one graph (cairn_simulate's worlds) and optimizes it in this process
// from four starts: the noisy odometry the front-end hands over ("file"), a BFS spanning tree,
// chordal relaxation, and the ground truth (the reference: the minimum next to the truth). It
// prints final chi2, iterations, seconds and the ATE against the ground truth; --json writes
// the rows.
//
//   cairn_bench_init [--world=sphere] [--poses=2500] [--rotation_sigmas=0.05,0.1,0.2,0.3]
#include <cstdio>
#include <string>
#include <vector>

#include <gflags/gflags.h>

#include "benchmarks/graph_ate.h"
#include "cairn/cli/failure.h"
#include "cairn/cli/json_output.h"
#include "cairn/cli/list_flags.h"
#include "cairn/cli/markdown_table.h"
#include "cairn/cli/peak_memory.h"
#include "cairn/cli/startup.h"
#include "cairn/cli/timers.h"
#include "cairn/core/spanning_tree.h"
#include "cairn/factors/builtin_factors.h"
#include "cairn/solvers/chordal_initialization.h"
#include "cairn/solvers/optimizer.h"
#include "cairn/toolkit/simulation.h"

DEFINE_string(world, "sphere", "simulated world: sphere, grid3d, manhattan, corridor, garage");
DEFINE_int64(poses, 2500, "poses per graph");
DEFINE_int32(poses_per_ring, 50, "sphere: poses per ring");
DEFINE_double(translation_sigma, 0.1, "metres per axis");
DEFINE_string(rotation_sigmas, "0.05,0.1,0.2,0.3",
              "comma-separated rotation noise levels, radians per axis");
DEFINE_uint32(seed, 1, "simulation seed");
DEFINE_int32(max_iterations, 200, "solver iteration cap for every start");
DEFINE_string(json, "", "write the rows as a JSON array to this path");

namespace {

using cairn::cli::Json;

const char* const kStarts[] = {"file", "spanning_tree", "chordal", "ground_truth"};

struct Row {
  double rotation_sigma = 0.0;
  std::string start;
  int vertices = 0, edges = 0;
  double init_seconds = 0.0;
  cairn::OptimizerSummary summary;
  double ate_rmse = 0.0;  // metres, after SE3 alignment
};

void to_json(Json& json, const Row& row) {
  json = {{"world", FLAGS_world},
          {"rotation_sigma", row.rotation_sigma},
          {"translation_sigma", FLAGS_translation_sigma},
          {"seed", FLAGS_seed},
          {"start", row.start},
          {"vertices", row.vertices},
          {"edges", row.edges},
          {"initial_chi2", row.summary.initial_chi2},
          {"final_chi2", row.summary.final_chi2},
          {"iterations", row.summary.iterations},
          {"init_seconds", row.init_seconds},
          {"solve_seconds", row.summary.solve_seconds},
          {"total_seconds", row.init_seconds + row.summary.total_seconds},
          {"ate_rmse", row.ate_rmse},
          {"termination", row.summary.termination},
          {"converged", row.summary.converged}};
}

// Moves `graph` to the start named `start`.
cairn::Status ApplyStart(const std::string& start, const cairn::SimulatedGraph& truth,
                         cairn::PoseGraph* graph) {
  if (start == "spanning_tree") return cairn::InitializeFromSpanningTree(graph);
  if (start == "chordal") return cairn::InitializeChordal(graph);
  if (start == "ground_truth") {
    for (size_t i = 0; i < truth.ids.size(); ++i) {
      CAIRN_RETURN_IF_ERROR(graph->SetEstimate(truth.ids[i], truth.ground_truth[i].data()));
    }
  }
  return cairn::Status::Ok();
}

// Prints the row in the table, flushed so that a long run shows its progress.
void PrintRow(const Row& row) {
  std::printf("| %s | %.2f | %s | %d | %d | %.6g | %.10g | %d | %.3f | %.3f | %.3f | %.4f | %s |\n",
              FLAGS_world.c_str(), row.rotation_sigma, row.start.c_str(), row.vertices, row.edges,
              row.summary.initial_chi2, row.summary.final_chi2, row.summary.iterations,
              row.init_seconds, row.summary.solve_seconds,
              row.init_seconds + row.summary.total_seconds, row.ate_rmse,
              row.summary.termination.c_str());
  std::fflush(stdout);
}

cairn::Status RunNoiseLevel(const cairn::FactorRegistry& registry, double rotation_sigma,
                            std::vector<Row>* rows) {
  cairn::SimulationOptions simulation;
  CAIRN_RETURN_IF_ERROR(cairn::ParseWorld(FLAGS_world, &simulation.world));
  simulation.pose_count = FLAGS_poses;
  simulation.poses_per_ring = FLAGS_poses_per_ring;
  simulation.translation_sigma = FLAGS_translation_sigma;
  simulation.rotation_sigma = rotation_sigma;
  simulation.seed = FLAGS_seed;
  cairn::PoseGraph simulated(&registry), truth_graph(&registry);
  cairn::SimulatedGraph truth;
  CAIRN_RETURN_IF_ERROR(cairn::Simulate(simulation, &simulated, &truth));
  CAIRN_RETURN_IF_ERROR(cairn::GroundTruthGraph(truth, &registry, &truth_graph));
  cairn::OptimizerOptions options = cairn::OptimizerOptions::FromEstimates();
  options.max_iterations = FLAGS_max_iterations;
  for (const char* start : kStarts) {
    Row row;
    row.rotation_sigma = rotation_sigma;
    row.start = start;
    row.vertices = static_cast<int>(simulated.vertices().size());
    row.edges = static_cast<int>(simulated.factors().size());
    cairn::PoseGraph graph = simulated;
    const cairn::cli::WallTimer init_timer;
    CAIRN_RETURN_IF_ERROR(ApplyStart(start, truth, &graph));
    row.init_seconds = init_timer.Seconds();
    CAIRN_RETURN_IF_ERROR(cairn::Optimize(&graph, options, &row.summary));
    CAIRN_RETURN_IF_ERROR(cairn::internal::GraphAteRmse(graph, truth_graph,
                                                        cairn::AlignmentType::kSE3, &row.ate_rmse));
    PrintRow(row);
    rows->push_back(row);
  }
  return cairn::Status::Ok();
}

}  // namespace

int main(int argc, char** argv) {
  cairn::cli::Start("initial guesses on simulated graphs: cairn_bench_init [--rotation_sigmas=...]",
                    &argc, &argv);
  std::vector<double> sigmas;
  cairn::cli::ExitIfError(
      cairn::cli::ParseNumberList("rotation_sigmas", FLAGS_rotation_sigmas, &sigmas));
  cairn::FactorRegistry registry;
  cairn::cli::ExitIfError(cairn::RegisterBuiltinFactors(&registry));
  cairn::cli::PrintMarkdownHeader({"world", "rotation sigma rad", "start", "V", "E", "initial chi2",
                                   "final chi2", "iterations", "init s", "solve s", "total s",
                                   "ATE rmse m", "termination"});
  std::vector<Row> rows;
  for (double sigma : sigmas) cairn::cli::ExitIfError(RunNoiseLevel(registry, sigma, &rows));
  std::printf("peak RSS %.1f MB\n", cairn::cli::PeakRssMegabytes());
  cairn::cli::ExitIfError(cairn::cli::WriteJson(FLAGS_json, rows));
  return 0;
}
