// cairn_bench_cycle: the cycle-space solver (Kelly & Unnikrishnan; cycle_space_solver.h) against
// the vertex-space Optimize, side by side in one run, on the datasets and on simulated few-loop
// graphs (a corridor with a handful of random loop closures, a 10,000-pose corridor with 20 like
// the paper's grocery store), then a scaling series: cycle-space time vs edges for a fixed loop
// count, with the fitted exponent.
//
// Vertex-space reference: chordal initialization, then Levenberg-Marquardt to tight tolerances
// (the files' own guesses of MIT and the TORO spheres do not converge in vertex space). Cycle
// space starts from the measurements (no initialization). Both hold the same gauge vertex where
// it is, so poses compare directly. Each row prints V, E, L, the total loop length, the stored
// entries of C H^-1 C^T (the Lagrange method's reduced system), iterations, seconds, chi2 of
// both, their relative difference, the largest pose difference and the largest loop error.
// Graphs whose solve takes under a second are solved --repetitions times; the fastest counts.
//
//   cairn_bench_cycle --data_dir=../shared/datasets --json=cycle.json
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <sstream>
#include <string>
#include <vector>

#include <gflags/gflags.h>
#include <glog/logging.h>

#include "benchmarks/dataset_files.h"
#include "benchmarks/peak_memory.h"
#include "cairn/core/atomic_file.h"
#include "cairn/solvers/chordal_initialization.h"
#include "cairn/core/graph_io.h"
#include "cairn/toolkit/json_writer.h"
#include "cairn/toolkit/openmp_thread_limit.h"
#include "cairn/solvers/optimizer.h"
#include "cairn/core/pose.h"
#include "cairn/toolkit/simulation.h"
#include "cairn/factors/builtin_factors.h"
#include "cairn/solvers/cycle_space_solver.h"

DEFINE_string(data_dir, "", "directory of the datasets; empty: simulated graphs only");
DEFINE_string(datasets, "MIT,parking-garage,sphere2500,city10000",
              "comma-separated base names; 'all' for every graph file in --data_dir");
DEFINE_string(methods, "lagrange,augmented_lagrangian", "cycle-space methods to run");
DEFINE_string(bases, "short", "cycle bases to run each method with: short, fundamental (comma-separated)");
DEFINE_bool(simulated, true, "also the simulated corridor (1000 poses, 5 loops) and grocery (10000 poses, 20 loops)");
DEFINE_string(scaling, "10000,30000,100000,300000,1000000", "scaling series: corridor pose counts (empty: none)");
DEFINE_int32(scaling_loops, 20, "random loop closures of every scaling graph");
DEFINE_double(scaling_rotation_sigma, 0.00005,
              "scaling graphs' rotation noise (rad per axis): small enough that the 70,000-step loops of the "
              "1M-pose graph converge (at 0.0002 it stalls at loop errors ~0.2)");
DEFINE_bool(scaling_vertex, true, "also time the vertex-space solver on the scaling graphs");
DEFINE_int64(scaling_vertex_max_poses, 200000,
             "scaling graphs above this many poses run cycle space only (vertex space took > 12 min at 1M)");
DEFINE_string(scaling_methods, "lagrange", "cycle-space methods of the scaling series");
DEFINE_int32(max_iterations, 100, "iterations of either solver");
DEFINE_int32(repetitions, 3,
             "solves of each solver on graphs whose first solve took under --repeat_below_seconds; the fastest "
             "counts (small graphs take milliseconds, where one run is mostly noise)");
DEFINE_double(repeat_below_seconds, 1.0, "see --repetitions");
DEFINE_string(json, "", "write the rows as a JSON array to this path");
DEFINE_double(sim_rotation_sigma, 0.002,
              "simulated graphs' rotation noise (rad per axis); scan-matched odometry like the paper's ladar. "
              "At the simulator's default 0.01 the heading drifts ~1 rad over 10,000 poses and neither solver "
              "converges from its start on the 20-loop corridor");
DEFINE_double(sim_translation_sigma, 0.02, "simulated graphs' translation noise (m per axis)");
DEFINE_int32(al_max_loops, 100, "run the augmented Lagrangian only on graphs with at most this many loops");

namespace {

using Clock = std::chrono::steady_clock;
double Since(Clock::time_point start) { return std::chrono::duration<double>(Clock::now() - start).count(); }

struct Row {
  std::string name, method, basis, series;
  int vertices = 0, edges = 0, loops = 0;
  long long loop_steps = 0, reduced_nonzeros = 0;
  // vertex space
  double chordal_seconds = 0, vertex_seconds = 0, vertex_chi2 = 0;
  int vertex_iterations = 0;
  bool vertex_converged = false, vertex_run = false;
  // cycle space
  double cycle_seconds = 0, cycle_chi2 = 0, max_loop_residual = 0;
  int cycle_iterations = 0, inner_iterations = 0, merit_evaluations = 0;
  double cycle_solve_seconds = 0, basis_seconds = 0, line_search_seconds = 0;
  bool cycle_converged = false;
  std::string cycle_termination;
  double relative_chi2 = 0, max_pose_difference = 0;
  std::string note;  // why cycle space did not run (a FailedPrecondition's message)
};

std::vector<std::string> Split(const std::string& list) {
  std::vector<std::string> items;
  std::stringstream stream(list);
  for (std::string item; std::getline(stream, item, ',');) {
    if (!item.empty()) items.push_back(item);
  }
  return items;
}

double MaxPoseDifference(const cairn::PoseGraph& a, const cairn::PoseGraph& b) {
  double worst = 0.0;
  for (size_t i = 0; i < a.vertices().size(); ++i) {
    const double* x = a.vertices()[i].estimate.data();
    const double* y = b.vertices()[i].estimate.data();
    if (cairn::IsPoseOfKind(a.vertices()[i], cairn::VertexKind::kSE2)) {
      worst = std::max({worst, std::abs(x[0] - y[0]), std::abs(x[1] - y[1]), std::abs(cairn::WrapAngle(x[2] - y[2]))});
    } else {
      const cairn::SE3 d = cairn::SE3::FromArray(x).Between(cairn::SE3::FromArray(y));
      worst = std::max({worst, d.t.cwiseAbs().maxCoeff(), Eigen::AngleAxisd(d.q).angle()});
    }
  }
  return worst;
}

cairn::Status RunVertex(const cairn::PoseGraph& input, Row* row, cairn::PoseGraph* result) {
  *result = input;
  const Clock::time_point start = Clock::now();
  CAIRN_RETURN_IF_ERROR(cairn::InitializeChordal(result));
  row->chordal_seconds = Since(start);
  cairn::OptimizerOptions options;
  options.max_iterations = FLAGS_max_iterations;
  options.function_tolerance = 1e-13;
  options.gradient_tolerance = 1e-13;
  options.parameter_tolerance = 1e-12;
  cairn::OptimizerSummary summary;
  CAIRN_RETURN_IF_ERROR(cairn::Optimize(result, options, &summary));
  row->vertex_seconds = summary.total_seconds;
  row->vertex_chi2 = summary.final_chi2;
  row->vertex_iterations = summary.iterations;
  row->vertex_converged = summary.converged;
  row->vertex_run = true;
  return cairn::Status::Ok();
}

cairn::Status RunCycle(const cairn::PoseGraph& input, const std::string& method, const std::string& basis, Row* row,
                       cairn::PoseGraph* result) {
  *result = input;
  cairn::CycleSolverOptions options;
  CAIRN_RETURN_IF_ERROR(cairn::ParseCycleMethod(method, &options.method));
  CAIRN_RETURN_IF_ERROR(cairn::ParseCycleBasisKind(basis, &options.basis));
  options.max_iterations = FLAGS_max_iterations;
  cairn::CycleSolverSummary summary;
  CAIRN_RETURN_IF_ERROR(cairn::OptimizeCycleSpace(result, options, &summary));
  row->method = method;
  row->vertices = summary.vertices;
  row->edges = summary.edges;
  row->loops = summary.loops;
  row->loop_steps = summary.loop_steps;
  row->reduced_nonzeros = summary.reduced_nonzeros;
  row->cycle_seconds = summary.total_seconds;
  row->cycle_chi2 = summary.final_chi2;
  row->max_loop_residual = summary.max_loop_residual;
  row->cycle_iterations = summary.iterations;
  row->merit_evaluations = summary.merit_evaluations;
  row->cycle_solve_seconds = summary.solve_seconds;
  row->basis_seconds = summary.basis_seconds;
  row->line_search_seconds = summary.line_search_seconds;
  row->inner_iterations = summary.inner_iterations;
  row->cycle_converged = summary.converged;
  row->cycle_termination = summary.termination;
  return cairn::Status::Ok();
}

void PrintHeader() {
  std::printf("| graph | method | basis | V | E | L | loop steps | nnz(C H^-1 C^T) | vertex it | vertex s (+chordal s) | "
              "vertex chi2 | cycle it | cycle s | cycle chi2 | rel. chi2 diff | max pose diff | max loop err | "
              "speed-up (vertex+chordal)/cycle |\n");
  std::printf("|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n");
}

void PrintRow(const Row& r) {
  char vertex[96] = "-", ratio[32] = "-";
  if (r.vertex_run) {
    std::snprintf(vertex, sizeof(vertex), "%d%s | %.3f (+%.3f) | %.10g", r.vertex_iterations,
                  r.vertex_converged ? "" : " (not conv.)", r.vertex_seconds, r.chordal_seconds, r.vertex_chi2);
    std::snprintf(ratio, sizeof(ratio), "%.1fx", (r.vertex_seconds + r.chordal_seconds) / r.cycle_seconds);
  } else {
    std::snprintf(vertex, sizeof(vertex), "- | - | -");
  }
  char iterations[64];
  if (r.inner_iterations > 0) {
    std::snprintf(iterations, sizeof(iterations), "%d (%d Ceres)", r.cycle_iterations, r.inner_iterations);
  } else {
    std::snprintf(iterations, sizeof(iterations), "%d", r.cycle_iterations);
  }
  std::printf("| %s | %s | %s | %d | %d | %d | %lld | %lld | %s | %s%s | %.3f | %.10g | %.1e | %.1e | %.1e | %s |\n",
              r.name.c_str(), r.method.c_str(), r.basis.c_str(), r.vertices, r.edges, r.loops, r.loop_steps, r.reduced_nonzeros,
              vertex, iterations, r.cycle_converged ? "" : (" (" + r.cycle_termination + ")").c_str(), r.cycle_seconds, r.cycle_chi2,
              r.vertex_run ? r.relative_chi2 : NAN, r.vertex_run ? r.max_pose_difference : NAN, r.max_loop_residual,
              ratio);
  std::fflush(stdout);
}

cairn::Status RunGraph(const std::string& name, const std::string& series, const cairn::PoseGraph& graph,
                       const std::vector<std::string>& methods, const std::vector<std::string>& bases, bool vertex,
                       std::vector<Row>* rows) {
  cairn::PoseGraph vertex_result(&graph.registry());
  Row base;
  base.name = name;
  base.series = series;
  if (vertex) {
    CAIRN_RETURN_IF_ERROR(RunVertex(graph, &base, &vertex_result));
    for (int r = 1; r < FLAGS_repetitions && base.vertex_seconds + base.chordal_seconds < FLAGS_repeat_below_seconds; ++r) {
      Row again = base;
      CAIRN_RETURN_IF_ERROR(RunVertex(graph, &again, &vertex_result));
      if (again.vertex_seconds + again.chordal_seconds < base.vertex_seconds + base.chordal_seconds) base = again;
    }
  }
  for (const std::string& method : methods) {
    for (const std::string& basis : bases) {
      Row row = base;
      cairn::PoseGraph cycle_result(&graph.registry());
      row.method = method;
      row.basis = basis;
      row.vertices = static_cast<int>(graph.vertices().size());
      row.edges = static_cast<int>(graph.factors().size());
      row.loops = row.edges - row.vertices + static_cast<int>(graph.ConnectedComponents().size());
      if (method == "augmented_lagrangian" && row.loops > FLAGS_al_max_loops) continue;
      cairn::Status status = RunCycle(graph, method, basis, &row, &cycle_result);
      for (int r = 1; status.ok() && r < FLAGS_repetitions && row.cycle_seconds < FLAGS_repeat_below_seconds; ++r) {
        Row again = row;
        status = RunCycle(graph, method, basis, &again, &cycle_result);
        if (status.ok() && again.cycle_seconds < row.cycle_seconds) row = again;
      }
      if (status.code() == cairn::Status::Code::kFailedPrecondition) {
        row.note = status.message();
        std::printf("| %s | %s | %s | %d | %d | %d | not run: %s |\n", name.c_str(), method.c_str(), basis.c_str(),
                    row.vertices, row.edges, row.loops, row.note.c_str());
        std::fflush(stdout);
        rows->push_back(row);
        continue;
      }
      CAIRN_RETURN_IF_ERROR(status);
      if (vertex) {
        row.relative_chi2 = std::abs(row.cycle_chi2 - row.vertex_chi2) / row.vertex_chi2;
        row.max_pose_difference = MaxPoseDifference(cycle_result, vertex_result);
      }
      PrintRow(row);
      rows->push_back(row);
    }
  }
  return cairn::Status::Ok();
}

cairn::Status Corridor(int64_t poses, int64_t loops, double rotation_sigma, cairn::PoseGraph* graph) {
  cairn::SimulationOptions options;
  options.world = cairn::World::kCorridor;
  options.pose_count = poses;
  options.random_loop_closures = loops;
  options.rotation_sigma = rotation_sigma;
  options.translation_sigma = FLAGS_sim_translation_sigma;
  return cairn::Simulate(options, graph, nullptr);
}

std::string RowsAsJson(const std::vector<Row>& rows) {
  std::string out = "[\n";
  for (size_t i = 0; i < rows.size(); ++i) {
    const Row& r = rows[i];
    cairn::JsonObject json;
    json.Add("graph", r.name)
        .Add("series", r.series)
        .Add("method", r.method)
        .Add("basis", r.basis)
        .Add("vertices", r.vertices)
        .Add("edges", r.edges)
        .Add("loops", r.loops)
        .Add("loop_steps", static_cast<double>(r.loop_steps))
        .Add("reduced_nonzeros", static_cast<double>(r.reduced_nonzeros))
        .Add("vertex_run", r.vertex_run)
        .Add("chordal_seconds", r.chordal_seconds)
        .Add("vertex_seconds", r.vertex_seconds)
        .Add("vertex_iterations", r.vertex_iterations)
        .Add("vertex_converged", r.vertex_converged)
        .Add("vertex_chi2", r.vertex_chi2)
        .Add("cycle_seconds", r.cycle_seconds)
        .Add("cycle_iterations", r.cycle_iterations)
        .Add("cycle_merit_evaluations", r.merit_evaluations)
        .Add("cycle_solve_seconds", r.cycle_solve_seconds)
        .Add("cycle_basis_seconds", r.basis_seconds)
        .Add("cycle_line_search_seconds", r.line_search_seconds)
        .Add("cycle_inner_iterations", r.inner_iterations)
        .Add("cycle_converged", r.cycle_converged)
        .Add("cycle_termination", r.cycle_termination)
        .Add("cycle_chi2", r.cycle_chi2)
        .Add("max_loop_residual", r.max_loop_residual)
        .Add("relative_chi2_difference", r.relative_chi2)
        .Add("max_pose_difference", r.max_pose_difference)
        .Add("note", r.note);
    out += "  " + json.ToString() + (i + 1 < rows.size() ? ",\n" : "\n");
  }
  return out + "]\n";
}

// Least-squares slope of log(seconds) against log(edges).
double FittedExponent(const std::vector<double>& edges, const std::vector<double>& seconds) {
  const size_t n = edges.size();
  double sx = 0, sy = 0, sxx = 0, sxy = 0;
  for (size_t i = 0; i < n; ++i) {
    const double x = std::log(edges[i]), y = std::log(seconds[i]);
    sx += x;
    sy += y;
    sxx += x * x;
    sxy += x * y;
  }
  return (n * sxy - sx * sy) / (n * sxx - sx * sx);
}

}  // namespace

int main(int argc, char** argv) {
  cairn::ReexecWithOpenMpThreadLimit(argv);
  gflags::SetUsageMessage("cycle space vs vertex space: cairn_bench_cycle --data_dir=DIR");
  gflags::ParseCommandLineFlags(&argc, &argv, true);
  google::InitGoogleLogging(argv[0]);
  FLAGS_logtostderr = true;
  const auto fail = [](const cairn::Status& status) {
    std::fprintf(stderr, "cairn_bench_cycle: %s\n", status.message().c_str());
    return 1;
  };
  cairn::FactorRegistry registry;
  cairn::Status status = cairn::RegisterBuiltinFactors(&registry);
  if (!status.ok()) return fail(status);
  const std::vector<std::string> methods = Split(FLAGS_methods);
  cairn::CycleSolverOptions::Method parsed;
  for (const std::string& method : Split(FLAGS_methods + "," + FLAGS_scaling_methods)) {
    status = cairn::ParseCycleMethod(method, &parsed);
    if (!status.ok()) return fail(status);
  }
  const std::vector<std::string> bases = Split(FLAGS_bases);
  if (bases.empty()) return fail(cairn::Status::InvalidArgument("--bases is empty"));
  cairn::CycleBasisKind parsed_basis;
  for (const std::string& basis : bases) {
    status = cairn::ParseCycleBasisKind(basis, &parsed_basis);
    if (!status.ok()) return fail(status);
  }
  std::vector<Row> rows;
  PrintHeader();
  std::fflush(stdout);
  if (!FLAGS_data_dir.empty()) {
    std::vector<cairn::internal::DatasetFile> files;
    const std::vector<std::string> names =
        FLAGS_datasets == "all" ? std::vector<std::string>{} : cairn::internal::SplitDatasetNames(FLAGS_datasets);
    status = cairn::internal::FindDatasets(FLAGS_data_dir, names, &files);
    if (!status.ok()) return fail(status);
    for (const auto& file : files) {
      if (file.path.empty()) return fail(cairn::Status::NotFound(file.name + ": no such dataset in " + FLAGS_data_dir));
      cairn::PoseGraph graph(&registry);
      cairn::ReadReport report;
      status = cairn::ReadGraph(file.path, cairn::GraphFormat::kAuto, cairn::ReadOptions(), &graph, &report);
      if (status.ok()) status = RunGraph(file.name, "dataset", graph, methods, bases, true, &rows);
      if (!status.ok()) return fail(status.WithPrefix(file.name));
    }
  }
  if (FLAGS_simulated) {
    for (const auto& [name, poses, loops] : {std::tuple<const char*, int64_t, int64_t>{"corridor (5 loops)", 1000, 5},
                                             {"grocery-like corridor (20 loops)", 10000, 20}}) {
      cairn::PoseGraph graph(&registry);
      status = Corridor(poses, loops, FLAGS_sim_rotation_sigma, &graph);
      if (status.ok()) status = RunGraph(name, "simulated", graph, methods, bases, true, &rows);
      if (!status.ok()) return fail(status.WithPrefix(name));
    }
  }
  // The Lagrange solve's two kinds of work, timed apart: an iteration (linearize, form and
  // factor C H^-1 C^T, the block-diagonal update) and a line-search trial point (chi2 and loop
  // errors), both O(E + loop steps). Their counts grow with the graph (longer loops start
  // farther from closed; at the round-off floor the line search backtracks), so the seconds
  // per iteration and per trial point are the linearity check.
  std::vector<double> edges, seconds, per_iteration, per_trial, basis;
  std::vector<int> iterations, evaluations;
  const std::vector<std::string> scaling_methods = Split(FLAGS_scaling_methods);
  if (!Split(FLAGS_scaling).empty() && scaling_methods.empty()) {
    return fail(cairn::Status::InvalidArgument("--scaling_methods is empty"));
  }
  for (const std::string& item : Split(FLAGS_scaling)) {
    const int64_t poses = std::atoll(item.c_str());
    cairn::PoseGraph graph(&registry);
    const std::string name = "scaling corridor " + item + " poses";
    status = Corridor(poses, FLAGS_scaling_loops, FLAGS_scaling_rotation_sigma, &graph);
    const size_t before = rows.size();
    const bool vertex = FLAGS_scaling_vertex && poses <= FLAGS_scaling_vertex_max_poses;
    if (status.ok()) status = RunGraph(name, "scaling", graph, {scaling_methods.front()}, {bases.front()}, vertex, &rows);
    if (!status.ok()) return fail(status.WithPrefix(name));
    if (rows.size() == before || !rows[before].note.empty()) continue;  // skipped or refused: not in the fit
    const Row& row = rows[before];
    edges.push_back(row.edges);
    seconds.push_back(row.cycle_seconds);
    basis.push_back(row.basis_seconds);
    iterations.push_back(row.cycle_iterations);
    evaluations.push_back(row.merit_evaluations);
    per_iteration.push_back((row.cycle_solve_seconds - row.line_search_seconds) / std::max(row.cycle_iterations, 1));
    per_trial.push_back(row.line_search_seconds / std::max(row.merit_evaluations, 1));
  }
  if (edges.size() >= 2) {
    std::printf("\nscaling (%s, %s basis, %d loops): ", scaling_methods.front().c_str(), bases.front().c_str(),
                FLAGS_scaling_loops);
    for (size_t i = 0; i < edges.size(); ++i) std::printf("%s%.0f edges %.3f s", i ? ", " : "", edges[i], seconds[i]);
    std::printf("\nfitted exponent (seconds ~ edges^k): k = %.2f\n", FittedExponent(edges, seconds));
    std::printf("per iteration / per line-search trial point / basis: ");
    for (size_t i = 0; i < edges.size(); ++i) {
      std::printf("%s%.0f edges %.4f s (%d it) / %.4f s (%d) / %.4f s", i ? ", " : "", edges[i], per_iteration[i],
                  iterations[i], per_trial[i], evaluations[i], basis[i]);
    }
    std::printf("\nfitted exponents (~ edges^k): per iteration k = %.2f, per trial point k = %.2f, basis k = %.2f\n",
                FittedExponent(edges, per_iteration), FittedExponent(edges, per_trial), FittedExponent(edges, basis));
  }
  std::printf("peak RSS %.1f MB\n", cairn::internal::PeakRssMegabytes());
  if (!FLAGS_json.empty()) {
    status = cairn::WriteFileAtomically(FLAGS_json, RowsAsJson(rows));
    if (!status.ok()) return fail(status);
  }
  return 0;
}
