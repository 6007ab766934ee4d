// cairn_bench_init: how the initial guess decides where a local solver ends. For each rotation
// noise level it simulates one graph (cairn_simulate's worlds) and optimizes it in this process
// from four starts: the noisy odometry the front-end hands over ("file"), a BFS spanning tree,
// chordal relaxation, and the ground truth (the reference: the minimum next to the truth). It
// prints final chi2, iterations, seconds and the ATE against the ground truth; --json writes
// the rows.
//
//   cairn_bench_init [--world=sphere] [--poses=2500] [--rotation_sigmas=0.05,0.1,0.2,0.3]
#include <chrono>
#include <cstdio>
#include <sstream>
#include <string>
#include <vector>

#include <gflags/gflags.h>
#include <glog/logging.h>

#include "benchmarks/peak_memory.h"
#include "cairn/core/atomic_file.h"
#include "cairn/solvers/chordal_initialization.h"
#include "cairn/toolkit/json_writer.h"
#include "cairn/toolkit/openmp_thread_limit.h"
#include "cairn/solvers/optimizer.h"
#include "cairn/toolkit/simulation.h"
#include "cairn/core/spanning_tree.h"
#include "cairn/toolkit/trajectory.h"
#include "cairn/toolkit/trajectory_evaluation.h"
#include "cairn/factors/builtin_factors.h"

DEFINE_string(world, "sphere", "simulated world: sphere, grid3d, manhattan, corridor, garage");
DEFINE_int64(poses, 2500, "poses per graph");
DEFINE_int32(poses_per_ring, 50, "sphere: poses per ring");
DEFINE_double(translation_sigma, 0.1, "metres per axis");
DEFINE_string(rotation_sigmas, "0.05,0.1,0.2,0.3", "comma-separated rotation noise levels, radians per axis");
DEFINE_uint32(seed, 1, "simulation seed");
DEFINE_int32(max_iterations, 200, "solver iteration cap for every start");
DEFINE_string(json, "", "write the rows as a JSON array to this path");

namespace {

const char* const kStarts[] = {"file", "spanning_tree", "chordal", "ground_truth"};

struct Row {
  double rotation_sigma = 0.0;
  std::string start;
  int vertices = 0, edges = 0;
  double init_seconds = 0.0;
  cairn::OptimizerSummary summary;
  double ate_rmse = 0.0;  // metres, after SE3 alignment
};

// Moves `graph` to the start named `start`.
cairn::Status ApplyStart(const std::string& start, const cairn::SimulatedGraph& truth, cairn::PoseGraph* graph) {
  if (start == "spanning_tree") return cairn::InitializeFromSpanningTree(graph);
  if (start == "chordal") return cairn::InitializeChordal(graph);
  if (start == "ground_truth") {
    for (size_t i = 0; i < truth.ids.size(); ++i) {
      CAIRN_RETURN_IF_ERROR(graph->SetEstimate(truth.ids[i], truth.ground_truth[i].data()));
    }
  }
  return cairn::Status::Ok();
}

cairn::Status AteRmse(const cairn::PoseGraph& estimate, const cairn::PoseGraph& truth, double* rmse) {
  std::vector<cairn::PosePair> pairs;
  CAIRN_RETURN_IF_ERROR(
      cairn::AssociateById(cairn::TrajectoryFromGraph(estimate), cairn::TrajectoryFromGraph(truth), &pairs));
  cairn::AteResult ate;
  CAIRN_RETURN_IF_ERROR(cairn::ComputeAte(pairs, cairn::AlignmentType::kSE3, &ate));
  *rmse = ate.statistics.rmse;
  return cairn::Status::Ok();
}

cairn::Status RunNoiseLevel(const cairn::FactorRegistry& registry, double rotation_sigma, std::vector<Row>* rows) {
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
  cairn::OptimizerOptions options;
  options.max_iterations = FLAGS_max_iterations;
  for (const char* start : kStarts) {
    Row row;
    row.rotation_sigma = rotation_sigma;
    row.start = start;
    row.vertices = static_cast<int>(simulated.vertices().size());
    row.edges = static_cast<int>(simulated.factors().size());
    cairn::PoseGraph graph = simulated;
    const auto init_start = std::chrono::steady_clock::now();
    CAIRN_RETURN_IF_ERROR(ApplyStart(start, truth, &graph));
    row.init_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - init_start).count();
    CAIRN_RETURN_IF_ERROR(cairn::Optimize(&graph, options, &row.summary));
    CAIRN_RETURN_IF_ERROR(AteRmse(graph, truth_graph, &row.ate_rmse));
    std::printf("| %s | %.2f | %s | %d | %d | %.6g | %.10g | %d | %.3f | %.3f | %.3f | %.4f | %s |\n", FLAGS_world.c_str(),
                rotation_sigma, start, row.vertices, row.edges, row.summary.initial_chi2, row.summary.final_chi2,
                row.summary.iterations, row.init_seconds, row.summary.solve_seconds,
                row.init_seconds + row.summary.total_seconds, row.ate_rmse, row.summary.termination.c_str());
    std::fflush(stdout);
    rows->push_back(row);
  }
  return cairn::Status::Ok();
}

std::string RowsAsJson(const std::vector<Row>& rows) {
  std::string out = "[\n";
  for (size_t i = 0; i < rows.size(); ++i) {
    const Row& row = rows[i];
    cairn::JsonObject json;
    json.Add("world", FLAGS_world)
        .Add("rotation_sigma", row.rotation_sigma)
        .Add("translation_sigma", FLAGS_translation_sigma)
        .Add("seed", static_cast<int>(FLAGS_seed))
        .Add("start", row.start)
        .Add("vertices", row.vertices)
        .Add("edges", row.edges)
        .Add("initial_chi2", row.summary.initial_chi2)
        .Add("final_chi2", row.summary.final_chi2)
        .Add("iterations", row.summary.iterations)
        .Add("init_seconds", row.init_seconds)
        .Add("solve_seconds", row.summary.solve_seconds)
        .Add("total_seconds", row.init_seconds + row.summary.total_seconds)
        .Add("ate_rmse", row.ate_rmse)
        .Add("termination", row.summary.termination);
    out += "  " + json.ToString() + (i + 1 < rows.size() ? ",\n" : "\n");
  }
  return out + "]\n";
}

}  // namespace

int main(int argc, char** argv) {
  cairn::ReexecWithOpenMpThreadLimit(argv);
  gflags::SetUsageMessage("initial guesses on simulated graphs: cairn_bench_init [--rotation_sigmas=...]");
  gflags::ParseCommandLineFlags(&argc, &argv, true);
  google::InitGoogleLogging(argv[0]);
  FLAGS_logtostderr = true;

  std::vector<double> sigmas;
  std::stringstream list(FLAGS_rotation_sigmas);
  for (std::string item; std::getline(list, item, ',');) {
    char* end = nullptr;
    const double sigma = std::strtod(item.c_str(), &end);
    if (item.empty() || *end != '\0') {
      std::fprintf(stderr, "cairn_bench_init: bad --rotation_sigmas entry '%s'\n", item.c_str());
      return 1;
    }
    sigmas.push_back(sigma);
  }
  cairn::FactorRegistry registry;
  cairn::Status status = cairn::RegisterBuiltinFactors(&registry);
  std::printf("| world | rotation sigma rad | start | V | E | initial chi2 | final chi2 | iterations | init s | "
              "solve s | total s | ATE rmse m | termination |\n");
  std::printf("|---|---|---|---|---|---|---|---|---|---|---|---|---|\n");
  std::vector<Row> rows;
  for (size_t i = 0; i < sigmas.size() && status.ok(); ++i) status = RunNoiseLevel(registry, sigmas[i], &rows);
  if (!status.ok()) {
    std::fprintf(stderr, "cairn_bench_init: %s\n", status.message().c_str());
    return 1;
  }
  std::printf("peak RSS %.1f MB\n", cairn::internal::PeakRssMegabytes());
  if (!FLAGS_json.empty()) {
    status = cairn::WriteFileAtomically(FLAGS_json, RowsAsJson(rows));
    if (!status.ok()) {
      std::fprintf(stderr, "cairn_bench_init: %s\n", status.message().c_str());
      return 1;
    }
  }
  return 0;
}
