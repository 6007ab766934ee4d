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
#include <cmath>
#include <cstdio>
#include <string>
#include <tuple>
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
#include "cairn/core/pose.h"
#include "cairn/factors/builtin_factors.h"
#include "cairn/solvers/chordal_initialization.h"
#include "cairn/solvers/cycle_space_solver.h"
#include "cairn/solvers/optimizer.h"
#include "cairn/toolkit/simulation.h"

DEFINE_string(data_dir, "", "directory of the datasets; empty: simulated graphs only");
DEFINE_string(datasets, "MIT,parking-garage,sphere2500,city10000",
              "comma-separated base names; 'all' for every graph file in --data_dir");
DEFINE_string(methods, "lagrange,augmented_lagrangian", "cycle-space methods to run");
DEFINE_string(bases, "short",
              "cycle bases to run each method with: short, fundamental (comma-separated)");
DEFINE_bool(
    simulated, true,
    "also the simulated corridor (1000 poses, 5 loops) and grocery (10000 poses, 20 loops)");
DEFINE_string(scaling, "10000,30000,100000,300000,1000000",
              "scaling series: corridor pose counts (empty: none)");
DEFINE_int32(scaling_loops, 20, "random loop closures of every scaling graph");
DEFINE_double(
    scaling_rotation_sigma, 0.00005,
    "scaling graphs' rotation noise (rad per axis): small enough that the 70,000-step loops of the "
    "1M-pose graph converge (at 0.0002 it stalls at loop errors ~0.2)");
DEFINE_bool(scaling_vertex, true, "also time the vertex-space solver on the scaling graphs");
DEFINE_int64(
    scaling_vertex_max_poses, 200000,
    "scaling graphs above this many poses run cycle space only (vertex space took > 12 min at 1M)");
DEFINE_string(scaling_methods, "lagrange", "cycle-space methods of the scaling series");
DEFINE_int32(max_iterations, 100, "iterations of either solver");
DEFINE_int32(repetitions, 3,
             "solves of each solver on graphs whose first solve took under --repeat_below_seconds; "
             "the fastest counts (small graphs take milliseconds, where one run is mostly noise)");
DEFINE_double(repeat_below_seconds, 1.0, "see --repetitions");
DEFINE_string(json, "", "write the rows as a JSON array to this path");
DEFINE_double(sim_rotation_sigma, 0.002,
              "simulated graphs' rotation noise (rad per axis); scan-matched odometry like the "
              "paper's ladar. At the simulator's default 0.01 the heading drifts ~1 rad over "
              "10,000 poses and neither solver converges from its start on the 20-loop corridor");
DEFINE_double(sim_translation_sigma, 0.02, "simulated graphs' translation noise (m per axis)");
DEFINE_int32(al_max_loops, 100,
             "run the augmented Lagrangian only on graphs with at most this many loops");

namespace {

using cairn::cli::SplitList;

// One row: a graph solved in cycle space with one method and basis, next to vertex space.
struct Row {
  std::string graph, series, method, basis;
  int vertices = 0, edges = 0, loops = 0;
  long long loop_steps = 0, reduced_nonzeros = 0;
  // vertex space
  bool vertex_run = false;
  double chordal_seconds = 0, vertex_seconds = 0;
  int vertex_iterations = 0;
  bool vertex_converged = false;
  double vertex_chi2 = 0;
  // cycle space
  double cycle_seconds = 0;
  int cycle_iterations = 0, cycle_merit_evaluations = 0;
  double cycle_solve_seconds = 0, cycle_basis_seconds = 0, cycle_line_search_seconds = 0;
  int cycle_inner_iterations = 0;
  bool cycle_converged = false;
  std::string cycle_termination;
  double cycle_chi2 = 0, max_loop_residual = 0;
  double relative_chi2_difference = 0, max_pose_difference = 0;
  std::string note;        // why cycle space did not run (a FailedPrecondition's message)
  bool converged = false;  // cycle space and, when it ran, vertex space
};
CAIRN_CLI_JSON_FIELDS(Row, graph, series, method, basis, vertices, edges, loops, loop_steps,
                      reduced_nonzeros, vertex_run, chordal_seconds, vertex_seconds,
                      vertex_iterations, vertex_converged, vertex_chi2, cycle_seconds,
                      cycle_iterations, cycle_merit_evaluations, cycle_solve_seconds,
                      cycle_basis_seconds, cycle_line_search_seconds, cycle_inner_iterations,
                      cycle_converged, cycle_termination, cycle_chi2, max_loop_residual,
                      relative_chi2_difference, max_pose_difference, note, converged)

double MaxPoseDifference(const cairn::PoseGraph& a, const cairn::PoseGraph& b) {
  double worst = 0.0;
  for (size_t i = 0; i < a.vertices().size(); ++i) {
    const double* x = a.vertices()[i].estimate.data();
    const double* y = b.vertices()[i].estimate.data();
    if (cairn::IsPoseOfKind(a.vertices()[i], cairn::VertexKind::kSE2)) {
      worst = std::max({worst, std::abs(x[0] - y[0]), std::abs(x[1] - y[1]),
                        std::abs(cairn::WrapAngle(x[2] - y[2]))});
    } else {
      const cairn::SE3 d = cairn::SE3::FromArray(x).Between(cairn::SE3::FromArray(y));
      worst = std::max({worst, d.t.cwiseAbs().maxCoeff(), Eigen::AngleAxisd(d.q).angle()});
    }
  }
  return worst;
}

cairn::Status RunVertex(const cairn::PoseGraph& input, Row* row, cairn::PoseGraph* result) {
  *result = input;
  const cairn::cli::WallTimer timer;
  CAIRN_RETURN_IF_ERROR(cairn::InitializeChordal(result));
  row->chordal_seconds = timer.Seconds();
  cairn::OptimizerOptions options = cairn::OptimizerOptions::FromEstimates();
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

cairn::Status RunCycle(const cairn::PoseGraph& input, const std::string& method,
                       const std::string& basis, Row* row, cairn::PoseGraph* result) {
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
  row->cycle_merit_evaluations = summary.merit_evaluations;
  row->cycle_solve_seconds = summary.solve_seconds;
  row->cycle_basis_seconds = summary.basis_seconds;
  row->cycle_line_search_seconds = summary.line_search_seconds;
  row->cycle_inner_iterations = summary.inner_iterations;
  row->cycle_converged = summary.converged;
  row->cycle_termination = summary.termination;
  return cairn::Status::Ok();
}

void PrintHeader() {
  cairn::cli::PrintMarkdownHeader(
      {"graph", "method", "basis", "V", "E", "L", "loop steps", "nnz(C H^-1 C^T)", "vertex it",
       "vertex s (+chordal s)", "vertex chi2", "cycle it", "cycle s", "cycle chi2",
       "rel. chi2 diff", "max pose diff", "max loop err", "speed-up (vertex+chordal)/cycle"});
}

void PrintRow(const Row& r) {
  char vertex[96] = "-", ratio[32] = "-";
  if (r.vertex_run) {
    std::snprintf(vertex, sizeof(vertex), "%d%s | %.3f (+%.3f) | %.10g", r.vertex_iterations,
                  r.vertex_converged ? "" : " (not conv.)", r.vertex_seconds, r.chordal_seconds,
                  r.vertex_chi2);
    std::snprintf(ratio, sizeof(ratio), "%.1fx",
                  (r.vertex_seconds + r.chordal_seconds) / r.cycle_seconds);
  } else {
    std::snprintf(vertex, sizeof(vertex), "- | - | -");
  }
  char iterations[64];
  if (r.cycle_inner_iterations > 0) {
    std::snprintf(iterations, sizeof(iterations), "%d (%d Ceres)", r.cycle_iterations,
                  r.cycle_inner_iterations);
  } else {
    std::snprintf(iterations, sizeof(iterations), "%d", r.cycle_iterations);
  }
  std::printf(
      "| %s | %s | %s | %d | %d | %d | %lld | %lld | %s | %s%s | %.3f | %.10g | %.1e | %.1e | %.1e "
      "| %s |\n",
      r.graph.c_str(), r.method.c_str(), r.basis.c_str(), r.vertices, r.edges, r.loops,
      r.loop_steps, r.reduced_nonzeros, vertex, iterations,
      r.cycle_converged ? "" : (" (" + r.cycle_termination + ")").c_str(), r.cycle_seconds,
      r.cycle_chi2, r.vertex_run ? r.relative_chi2_difference : NAN,
      r.vertex_run ? r.max_pose_difference : NAN, r.max_loop_residual, ratio);
  std::fflush(stdout);
}

cairn::Status RunGraph(const std::string& name, const std::string& series,
                       const cairn::PoseGraph& graph, const std::vector<std::string>& methods,
                       const std::vector<std::string>& bases, bool vertex, std::vector<Row>* rows) {
  cairn::PoseGraph vertex_result(&graph.registry());
  Row base;
  base.graph = name;
  base.series = series;
  if (vertex) {
    CAIRN_RETURN_IF_ERROR(RunVertex(graph, &base, &vertex_result));
    for (int r = 1; r < FLAGS_repetitions &&
                    base.vertex_seconds + base.chordal_seconds < FLAGS_repeat_below_seconds;
         ++r) {
      Row again = base;
      CAIRN_RETURN_IF_ERROR(RunVertex(graph, &again, &vertex_result));
      if (again.vertex_seconds + again.chordal_seconds < base.vertex_seconds + base.chordal_seconds)
        base = again;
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
      for (int r = 1;
           status.ok() && r < FLAGS_repetitions && row.cycle_seconds < FLAGS_repeat_below_seconds;
           ++r) {
        Row again = row;
        status = RunCycle(graph, method, basis, &again, &cycle_result);
        if (status.ok() && again.cycle_seconds < row.cycle_seconds) row = again;
      }
      if (status.code() == cairn::Status::Code::kFailedPrecondition) {
        row.note = status.message();
        std::printf("| %s | %s | %s | %d | %d | %d | not run: %s |\n", name.c_str(), method.c_str(),
                    basis.c_str(), row.vertices, row.edges, row.loops, row.note.c_str());
        std::fflush(stdout);
        rows->push_back(row);
        continue;
      }
      CAIRN_RETURN_IF_ERROR(status);
      if (vertex) {
        row.relative_chi2_difference = std::abs(row.cycle_chi2 - row.vertex_chi2) / row.vertex_chi2;
        row.max_pose_difference = MaxPoseDifference(cycle_result, vertex_result);
      }
      row.converged = row.cycle_converged && (!row.vertex_run || row.vertex_converged);
      PrintRow(row);
      rows->push_back(row);
    }
  }
  return cairn::Status::Ok();
}

cairn::Status Corridor(int64_t poses, int64_t loops, double rotation_sigma,
                       cairn::PoseGraph* graph) {
  cairn::SimulationOptions options;
  options.world = cairn::World::kCorridor;
  options.pose_count = poses;
  options.random_loop_closures = loops;
  options.rotation_sigma = rotation_sigma;
  options.translation_sigma = FLAGS_sim_translation_sigma;
  return cairn::Simulate(options, graph, nullptr);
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

// The flags naming what to run: --methods, --bases, --scaling and --scaling_methods, each
// checked.
struct Plan {
  std::vector<std::string> methods, bases, scaling_methods;
  std::vector<int64_t> scaling_poses;
};

cairn::Status MakePlan(Plan* plan) {
  plan->methods = SplitList(FLAGS_methods);
  plan->bases = SplitList(FLAGS_bases);
  plan->scaling_methods = SplitList(FLAGS_scaling_methods);
  cairn::CycleSolverOptions::Method method;
  for (const std::string& name : SplitList(FLAGS_methods + "," + FLAGS_scaling_methods)) {
    CAIRN_RETURN_IF_ERROR(cairn::ParseCycleMethod(name, &method));
  }
  if (plan->bases.empty()) return cairn::Status::InvalidArgument("--bases is empty");
  cairn::CycleBasisKind basis;
  for (const std::string& name : plan->bases) {
    CAIRN_RETURN_IF_ERROR(cairn::ParseCycleBasisKind(name, &basis));
  }
  CAIRN_RETURN_IF_ERROR(
      cairn::cli::ParseIntegerList("scaling", FLAGS_scaling, &plan->scaling_poses));
  if (!plan->scaling_poses.empty() && plan->scaling_methods.empty()) {
    return cairn::Status::InvalidArgument("--scaling_methods is empty");
  }
  return cairn::Status::Ok();
}

// The simulated few-loop corridors (--simulated).
cairn::Status RunSimulated(const cairn::FactorRegistry& registry, const Plan& plan,
                           std::vector<Row>* rows) {
  for (const auto& [name, poses, loops] :
       {std::tuple<const char*, int64_t, int64_t>{"corridor (5 loops)", 1000, 5},
        {"grocery-like corridor (20 loops)", 10000, 20}}) {
    cairn::PoseGraph graph(&registry);
    cairn::Status status = Corridor(poses, loops, FLAGS_sim_rotation_sigma, &graph);
    if (status.ok())
      status = RunGraph(name, "simulated", graph, plan.methods, plan.bases, true, rows);
    CAIRN_RETURN_IF_ERROR(status.WithPrefix(name));
  }
  return cairn::Status::Ok();
}

// The scaling series (--scaling) with the first scaling method and basis, then the fitted
// exponents. The Lagrange solve's two kinds of work are timed apart: an iteration (linearize,
// form and factor C H^-1 C^T, the block-diagonal update) and a line-search trial point (chi2 and
// loop errors), both O(E + loop steps). Their counts grow with the graph (longer loops start
// farther from closed; at the round-off floor the line search backtracks), so the seconds per
// iteration and per trial point are the linearity check.
cairn::Status RunScaling(const cairn::FactorRegistry& registry, const Plan& plan,
                         std::vector<Row>* rows) {
  std::vector<double> edges, seconds, per_iteration, per_trial, basis;
  std::vector<int> iterations, evaluations;
  for (const int64_t poses : plan.scaling_poses) {
    cairn::PoseGraph graph(&registry);
    const std::string name = "scaling corridor " + std::to_string(poses) + " poses";
    cairn::Status status =
        Corridor(poses, FLAGS_scaling_loops, FLAGS_scaling_rotation_sigma, &graph);
    const size_t before = rows->size();
    const bool vertex = FLAGS_scaling_vertex && poses <= FLAGS_scaling_vertex_max_poses;
    if (status.ok()) {
      status = RunGraph(name, "scaling", graph, {plan.scaling_methods.front()},
                        {plan.bases.front()}, vertex, rows);
    }
    CAIRN_RETURN_IF_ERROR(status.WithPrefix(name));
    if (rows->size() == before || !(*rows)[before].note.empty()) {
      continue;  // skipped or refused: not in the fit
    }
    const Row& row = (*rows)[before];
    edges.push_back(row.edges);
    seconds.push_back(row.cycle_seconds);
    basis.push_back(row.cycle_basis_seconds);
    iterations.push_back(row.cycle_iterations);
    evaluations.push_back(row.cycle_merit_evaluations);
    per_iteration.push_back((row.cycle_solve_seconds - row.cycle_line_search_seconds) /
                            std::max(row.cycle_iterations, 1));
    per_trial.push_back(row.cycle_line_search_seconds / std::max(row.cycle_merit_evaluations, 1));
  }
  if (edges.size() < 2) return cairn::Status::Ok();
  std::printf("\nscaling (%s, %s basis, %d loops): ", plan.scaling_methods.front().c_str(),
              plan.bases.front().c_str(), FLAGS_scaling_loops);
  for (size_t i = 0; i < edges.size(); ++i) {
    std::printf("%s%.0f edges %.3f s", i ? ", " : "", edges[i], seconds[i]);
  }
  std::printf("\nfitted exponent (seconds ~ edges^k): k = %.2f\n", FittedExponent(edges, seconds));
  std::printf("per iteration / per line-search trial point / basis: ");
  for (size_t i = 0; i < edges.size(); ++i) {
    std::printf("%s%.0f edges %.4f s (%d it) / %.4f s (%d) / %.4f s", i ? ", " : "", edges[i],
                per_iteration[i], iterations[i], per_trial[i], evaluations[i], basis[i]);
  }
  std::printf(
      "\n"
      "fitted exponents (~ edges^k): per iteration k = %.2f, per trial point k = %.2f, basis k = "
      "%.2f\n",
      FittedExponent(edges, per_iteration), FittedExponent(edges, per_trial),
      FittedExponent(edges, basis));
  return cairn::Status::Ok();
}

}  // namespace

int main(int argc, char** argv) {
  cairn::cli::Start("cycle space vs vertex space: cairn_bench_cycle --data_dir=DIR", &argc, &argv);
  Plan plan;
  cairn::cli::ExitIfError(MakePlan(&plan));
  cairn::FactorRegistry registry;
  cairn::cli::ExitIfError(cairn::RegisterBuiltinFactors(&registry));
  std::vector<Row> rows;
  PrintHeader();
  std::fflush(stdout);
  if (!FLAGS_data_dir.empty()) {
    cairn::cli::ExitIfError(cairn::cli::ForEachDataset(
        FLAGS_data_dir, FLAGS_datasets == "all" ? "" : FLAGS_datasets, registry,
        [&](const cairn::cli::DatasetFile& file, const cairn::PoseGraph& graph) {
          return RunGraph(file.name, "dataset", graph, plan.methods, plan.bases, true, &rows);
        }));
  }
  if (FLAGS_simulated) cairn::cli::ExitIfError(RunSimulated(registry, plan, &rows));
  cairn::cli::ExitIfError(RunScaling(registry, plan, &rows));
  std::printf("peak RSS %.1f MB\n", cairn::cli::PeakRssMegabytes());
  cairn::cli::ExitIfError(cairn::cli::WriteJson(FLAGS_json, rows));
  return 0;
}
