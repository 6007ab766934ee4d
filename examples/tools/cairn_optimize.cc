// cairn_optimize: reads a pose graph (g2o or TORO), optimizes it, prints a summary and writes
// the result. Without --input it optimizes an embedded default: a simulated noisy sphere.
//
//   cairn_optimize --input=sphere2500.g2o --output=out.g2o --summary_json=summary.json
#include <cerrno>
#include <chrono>
#include <cstdlib>
#include <cstdio>
#include <iostream>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include <gflags/gflags.h>
#include <glog/logging.h>

#include "cairn/core/atomic_file.h"
#include "cairn/solvers/chordal_initialization.h"
#include "cairn/solvers/covariance.h"
#include "cairn/toolkit/covariance_io.h"
#include "cairn/core/factor_plugin.h"
#include "cairn/core/graph_io.h"
#include "cairn/toolkit/graph_plot.h"
#include "cairn/toolkit/json_writer.h"
#include "cairn/toolkit/openmp_thread_limit.h"
#include "cairn/solvers/optimizer.h"
#include "cairn/solvers/prior_alignment.h"
#include "cairn/core/robust_kernel.h"
#include "cairn/toolkit/simulation.h"
#include "cairn/core/spanning_tree.h"
#include "cairn/toolkit/svg_plot.h"
#include "cairn/factors/builtin_factors.h"
#include "cairn/solvers/cycle_space_solver.h"
#include "cairn/hierarchy/hierarchical_solve.h"

DEFINE_string(input, "", "graph file (.g2o or .graph); empty: a simulated sphere");
DEFINE_string(output, "", "where to write the optimized graph (g2o format)");
DEFINE_string(format, "auto", "input format: auto (from the extension), g2o, toro");
DEFINE_string(plugins, "",
              "factor plugins to load before reading the input, comma-separated shared "
              "libraries (a.so,b.so) exporting cairn_factor_plugin (cairn/core/factor_plugin.h)");
DEFINE_string(init, "file",
              "initial guess: file (the file's vertices), spanning_tree (compose measurements "
              "along a BFS tree from each component's gauge vertex) or chordal (chordal rotation "
              "averaging, then translations); edges-only files get spanning_tree under 'file'");
DEFINE_bool(align_to_priors, true,
            "after --init=spanning_tree|chordal (or an edges-only file), move each component rigidly onto "
            "its absolute priors (those guesses start at the gauge vertex's pose, wherever the priors are)");
DEFINE_int32(max_iterations, 100, "maximum solver iterations");
DEFINE_string(solver, "lm", "lm (Levenberg-Marquardt), gn (Gauss-Newton), dogleg, cycle (cycle space: edge "
              "relative poses with hard loop equations, cairn/factors/cycle_space_solver.h), hierarchical "
              "(HOG-Man hierarchy built and optimized top-down, see --hierarchy_final_pass)");
DEFINE_string(cycle_method, "lagrange", "--solver=cycle: lagrange (constrained Gauss-Newton) or augmented_lagrangian");
DEFINE_string(cycle_basis, "short",
              "--solver=cycle: the loops enforced, short (shortest paths, sparse reduced system) or fundamental "
              "(spanning-tree paths)");
DEFINE_bool(hierarchy_final_pass, true,
            "--solver=hierarchical: finish with a full level-0 pass (Levenberg-Marquardt), the best map");
DEFINE_string(sparse_library, "suitesparse", "sparse Cholesky: suitesparse (CHOLMOD) or eigen");
DEFINE_double(function_tolerance, cairn::OptimizerOptions().function_tolerance,
              "stop when the relative cost change of a step falls below this");
DEFINE_double(initial_trust_region_radius, cairn::OptimizerOptions().initial_trust_region_radius,
              "Levenberg-Marquardt's initial trust region radius");
DEFINE_int32(threads, 1, "threads for Jacobian evaluation");
DEFINE_string(summary_json, "", "write the summary as JSON to this path");
DEFINE_bool(verbose, false, "print Ceres' per-iteration progress and its full report");
DEFINE_bool(skip_unknown_tags, false, "warn once per unknown tag and skip its lines");
DEFINE_bool(repair_information, false,
            "project information matrices that are not positive definite to the nearest "
            "positive-definite matrix instead of rejecting the file");
DEFINE_int32(sphere_rings, 20, "embedded default: rings of the simulated sphere");
DEFINE_int32(sphere_poses_per_ring, 40, "embedded default: poses per ring");
DEFINE_string(plot, "",
              "write an SVG of the graph before (initial guess, grey) and after optimization");
DEFINE_string(plot_view, "xy", "--plot's view: xy (top-down) or xz (side view)");
DEFINE_string(robust, "none",
              "robust kernel on the loop closures (binary edges between non-consecutive ids): none, "
              "huber, cauchy, tukey, dcs");
DEFINE_double(robust_width, cairn::RobustKernel().width,
              "the kernel's width in whitened-error units (sqrt of an edge's chi2), cairn/core/robust_kernel.h");
DEFINE_string(covariances, "",
              "write the optimized vertices' marginal covariances (world-frame perturbation, relative to "
              "the gauge) as JSON to this path");
DEFINE_string(covariance_vertices, "", "comma-separated vertex ids for --covariances; empty: all");

namespace {

int Fail(const cairn::Status& status) {
  std::cerr << "cairn_optimize: " << status.message() << "\n";
  return 1;
}

cairn::Status LoadGraph(cairn::PoseGraph* graph, cairn::ReadReport* report, std::string* name) {
  if (FLAGS_input.empty()) {
    cairn::SimulationOptions simulation;
    simulation.pose_count = static_cast<int64_t>(FLAGS_sphere_rings) * FLAGS_sphere_poses_per_ring;
    simulation.poses_per_ring = FLAGS_sphere_poses_per_ring;
    *name = "simulated sphere (" + std::to_string(FLAGS_sphere_rings) + " rings x " +
            std::to_string(simulation.poses_per_ring) + " poses)";
    return cairn::Simulate(simulation, graph, nullptr);
  }
  *name = FLAGS_input;
  cairn::GraphFormat format;
  CAIRN_RETURN_IF_ERROR(cairn::ParseGraphFormat(FLAGS_format, &format));
  cairn::ReadOptions options;
  options.skip_unknown_tags = FLAGS_skip_unknown_tags;
  options.repair_information = FLAGS_repair_information;
  return cairn::ReadGraph(FLAGS_input, format, options, graph, report);
}

// "3,7, 12" -> {3, 7, 12}; empty -> {}.
cairn::Status ParseIds(const std::string& list, std::vector<cairn::VertexId>* ids) {
  std::stringstream stream(list);
  for (std::string item; std::getline(stream, item, ',');) {
    if (item.find_first_not_of(' ') == std::string::npos) continue;
    char* end = nullptr;
    errno = 0;
    const long long id = std::strtoll(item.c_str(), &end, 10);
    if (errno != 0 || *end != '\0') {
      return cairn::Status::InvalidArgument("--covariance_vertices: '" + item + "' is not a vertex id");
    }
    ids->push_back(id);
  }
  return cairn::Status::Ok();
}

// Applies --init (the file's or simulator's estimates stay for "file"), then --align_to_priors
// where the guess was composed from measurements.
cairn::Status Initialize(bool vertices_from_factors, cairn::PoseGraph* graph, cairn::PriorAlignmentReport* aligned) {
  if (FLAGS_init == "spanning_tree") CAIRN_RETURN_IF_ERROR(cairn::InitializeFromSpanningTree(graph));
  if (FLAGS_init == "chordal") CAIRN_RETURN_IF_ERROR(cairn::InitializeChordal(graph));
  if (FLAGS_align_to_priors && (FLAGS_init != "file" || vertices_from_factors)) {
    CAIRN_RETURN_IF_ERROR(cairn::AlignToAbsolutePriors(graph, aligned));
  }
  return cairn::Status::Ok();
}

// --plot: the initial guess (grey) under the optimized graph, in one SVG.
cairn::Status WritePlot(const cairn::PoseGraph& before, const cairn::PoseGraph& after,
                        const std::string& name, const std::string& init,
                        const cairn::OptimizerSummary& summary, cairn::PlotOptions options) {
  cairn::GraphPlotSources sources;
  sources.estimate = &after;
  sources.estimate_label = "optimized";
  sources.initial = &before;
  sources.initial_label = init == "file"            ? "initial guess (the file's)"
                          : init == "spanning_tree" ? "initial guess (spanning tree)"
                                                    : "initial guess (" + init + ")";
  const size_t slash = name.find_last_of('/');
  char chi2[96];
  std::snprintf(chi2, sizeof(chi2), " (chi2 %.6g -> %.6g)", summary.initial_chi2,
                summary.final_chi2);
  options.title = (slash == std::string::npos ? name : name.substr(slash + 1)) +
                  ": before and after optimization" + chi2;
  std::vector<cairn::PlotLayer> layers;
  CAIRN_RETURN_IF_ERROR(cairn::MakeGraphPlotLayers(sources, &layers));
  return cairn::WriteSvgPlot(layers, options, FLAGS_plot);
}

// --solver=cycle: the cycle-space solver; its summary fills the fields the vertex-space one prints.
cairn::Status OptimizeInCycleSpace(cairn::PoseGraph* graph, int max_iterations, cairn::OptimizerSummary* summary,
                                   cairn::CycleSolverSummary* cycle) {
  cairn::CycleSolverOptions options;
  options.max_iterations = max_iterations;
  CAIRN_RETURN_IF_ERROR(cairn::ParseCycleMethod(FLAGS_cycle_method, &options.method));
  CAIRN_RETURN_IF_ERROR(cairn::ParseCycleBasisKind(FLAGS_cycle_basis, &options.basis));
  CAIRN_RETURN_IF_ERROR(cairn::OptimizeCycleSpace(graph, options, cycle));
  if (cycle->termination == "FAILURE") {  // as the vertex-space solvers: no output from a failed solve
    return cairn::Status::Internal("cycle-space solver failed after " + std::to_string(cycle->iterations) +
                                   " iterations (non-finite step or no decrease along it)");
  }
  summary->vertices = cycle->vertices;
  summary->factors = cycle->edges;
  summary->components = cycle->components;
  summary->initial_chi2 = summary->initial_objective = cycle->initial_chi2;
  summary->final_chi2 = summary->final_objective = cycle->final_chi2;
  summary->iterations = cycle->iterations;
  summary->termination = cycle->termination;
  summary->solve_seconds = cycle->solve_seconds;
  summary->total_seconds = cycle->total_seconds;
  return cairn::Status::Ok();
}

}  // namespace

int main(int argc, char** argv) {
  cairn::ReexecWithOpenMpThreadLimit(argv);
  gflags::SetUsageMessage("optimize a pose graph: cairn_optimize --input=FILE --output=FILE");
  gflags::ParseCommandLineFlags(&argc, &argv, true);
  google::InitGoogleLogging(argv[0]);
  FLAGS_logtostderr = true;

  cairn::OptimizerOptions options;
  options.max_iterations = FLAGS_max_iterations;
  options.num_threads = FLAGS_threads;
  options.function_tolerance = FLAGS_function_tolerance;
  options.initial_trust_region_radius = FLAGS_initial_trust_region_radius;
  options.verbose = FLAGS_verbose;
  const bool cycle_space = FLAGS_solver == "cycle";
  const bool hierarchical = FLAGS_solver == "hierarchical";
  cairn::CycleSolverOptions::Method cycle_method;
  cairn::Status status = cycle_space    ? cairn::ParseCycleMethod(FLAGS_cycle_method, &cycle_method)
                         : hierarchical ? cairn::Status::Ok()
                                        : cairn::ParseAlgorithm(FLAGS_solver, &options.algorithm);
  cairn::CycleBasisKind cycle_basis;
  if (status.ok() && cycle_space) status = cairn::ParseCycleBasisKind(FLAGS_cycle_basis, &cycle_basis);
  if (status.ok() && hierarchical && FLAGS_robust != "none") {
    status = cairn::Status::InvalidArgument("--solver=hierarchical does not take --robust (coarse edges are Gaussian)");
  }
  if (status.ok() && FLAGS_init != "file" && FLAGS_init != "spanning_tree" && FLAGS_init != "chordal") {
    status = cairn::Status::InvalidArgument("unknown --init '" + FLAGS_init +
                                            "' (file, spanning_tree, chordal)");
  }
  if (status.ok()) status = cairn::ParseSparseLibrary(FLAGS_sparse_library, &options.sparse_library);
  if (status.ok()) status = options.Validate();
  cairn::PlotOptions plot_options;
  if (status.ok()) status = cairn::ParsePlotView(FLAGS_plot_view, &plot_options.view);
  cairn::RobustKernel robust;
  robust.width = FLAGS_robust_width;
  if (status.ok()) status = cairn::ParseRobustKernelType(FLAGS_robust, &robust.type);
  if (status.ok()) status = robust.Validate().WithPrefix("--robust_width");
  std::vector<cairn::VertexId> covariance_ids;
  if (status.ok()) status = ParseIds(FLAGS_covariance_vertices, &covariance_ids);
  if (!status.ok()) return Fail(status);

  cairn::FactorRegistry registry;
  status = cairn::RegisterBuiltinFactors(&registry);
  if (status.ok()) status = cairn::LoadFactorPlugins(FLAGS_plugins, &registry);
  if (!status.ok()) return Fail(status);
  cairn::PoseGraph graph(&registry);
  cairn::ReadReport report;
  std::string name;
  status = LoadGraph(&graph, &report, &name);
  if (!status.ok()) return Fail(status);
  int robust_edges = 0;
  if (robust.type != cairn::RobustKernel::Type::kNone) {
    status = cairn::SetLoopClosureRobustKernels(robust, &graph, &robust_edges);
    if (!status.ok()) return Fail(status);
  }
  const auto init_start = std::chrono::steady_clock::now();
  cairn::PriorAlignmentReport aligned;
  status = Initialize(report.vertices_from_factors, &graph, &aligned);
  if (!status.ok()) return Fail(status);
  const int aligned_components = aligned.rigid + aligned.pose + aligned.translated;
  const double init_seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - init_start).count();
  // The plot's "before" is the optimizer's starting point, i.e. after --init.
  std::unique_ptr<cairn::PoseGraph> before;
  if (!FLAGS_plot.empty()) before = std::make_unique<cairn::PoseGraph>(graph);

  cairn::OptimizerSummary summary;
  double top_down_chi2 = 0.0;
  std::string levels;
  cairn::CycleSolverSummary cycle;
  status = cycle_space    ? OptimizeInCycleSpace(&graph, FLAGS_max_iterations, &summary, &cycle)
           : hierarchical ? cairn::internal::SolveHierarchical(options, FLAGS_hierarchy_final_pass, &graph,
                                                               &summary, &top_down_chi2, &levels)
                          : cairn::Optimize(&graph, options, &summary);
  if (!status.ok()) return Fail(status);
  if (!FLAGS_output.empty()) {
    status = cairn::WriteG2o(graph, FLAGS_output);
    if (!status.ok()) return Fail(status);
  }
  std::vector<cairn::VertexCovariance> covariances;
  if (!FLAGS_covariances.empty()) {
    status = cairn::ComputeMarginalCovariances(graph, covariance_ids, &covariances);
    if (status.ok()) status = cairn::WriteCovariancesJson(covariances, FLAGS_covariances);
    if (!status.ok()) return Fail(status);
  }
  if (before != nullptr) {
    const bool tree = report.vertices_from_factors && FLAGS_init == "file";
    status = WritePlot(*before, graph, name, tree ? "spanning_tree" : FLAGS_init, summary,
                       plot_options);
    if (!status.ok()) return Fail(status);
  }

  std::printf("input            %s\n", name.c_str());
  std::printf("vertices         %d\n", summary.vertices);
  std::printf("edges            %d\n", summary.factors);
  std::printf("components       %d%s\n", summary.components,
              summary.components > 1 ? " (disconnected: each has its own gauge)" : "");
  if (report.repaired_information > 0) {
    std::printf("repaired info    %d information matrices projected to positive definite\n",
                report.repaired_information);
  }
  if (report.skipped_lines > 0) std::printf("skipped lines    %d (unknown tags)\n", report.skipped_lines);
  std::printf("init             %s%s, %.4f s\n", FLAGS_init.c_str(),
              report.vertices_from_factors && FLAGS_init == "file"
                  ? " (no vertices in the file: spanning tree)"
                  : "",
              init_seconds);
  if (aligned_components > 0) {
    std::printf("aligned to priors %d components (%d rigid fit, %d one pose prior, %d translated)\n",
                aligned_components, aligned.rigid, aligned.pose, aligned.translated);
  }
  const std::string solver = cycle_space    ? "cycle (" + FLAGS_cycle_method + ")"
                             : hierarchical ? std::string("hierarchical")
                                            : std::string(cairn::AlgorithmName(options.algorithm));
  std::printf("solver           %s\n", solver.c_str());
  if (cycle_space) {
    std::printf("loops            %d (+%d path equations), %s basis, %lld steps\n", cycle.loops,
                cycle.path_equations, FLAGS_cycle_basis.c_str(), cycle.loop_steps);
    std::printf("max loop resid.  %.3g\n", cycle.max_loop_residual);
  }
  if (hierarchical) {
    std::printf("hierarchy        %s, level-0 chi2 top-down %.10g, final level-0 pass %s\n", levels.c_str(),
                top_down_chi2, FLAGS_hierarchy_final_pass ? "on (lm)" : "off");
  }
  if (robust_edges > 0) {
    std::printf("robust kernel    %s, width %g, on %d loop closures\n", FLAGS_robust.c_str(), robust.width,
                robust_edges);
    std::printf("objective        %.10g -> %.10g (robustified; chi2 below is without kernels)\n",
                summary.initial_objective, summary.final_objective);
  }
  std::printf("initial chi2     %.10g\n", summary.initial_chi2);
  std::printf("final chi2       %.10g\n", summary.final_chi2);
  std::printf("iterations       %d\n", summary.iterations);
  std::printf("termination      %s\n", summary.termination.c_str());
  std::printf("solve seconds    %.4f\n", summary.solve_seconds);
  std::printf("total seconds    %.4f\n", summary.total_seconds);
  if (!FLAGS_output.empty()) std::printf("output           %s\n", FLAGS_output.c_str());
  if (!FLAGS_plot.empty()) std::printf("plot             %s\n", FLAGS_plot.c_str());
  if (!FLAGS_covariances.empty()) {
    std::printf("covariances      %s (%zu vertices)\n", FLAGS_covariances.c_str(), covariances.size());
  }
  if (FLAGS_verbose) std::printf("%s\n", summary.ceres_report.c_str());

  if (!FLAGS_summary_json.empty()) {
    cairn::JsonObject json;
    json.Add("input", name)
        .Add("vertices", summary.vertices)
        .Add("edges", summary.factors)
        .Add("components", summary.components)
        .Add("repaired_information", report.repaired_information)
        .Add("init", FLAGS_init)
        .Add("init_seconds", init_seconds)
        .Add("aligned_to_priors", aligned_components)
        .Add("solver", solver)
        .Add("initial_chi2", summary.initial_chi2)
        .Add("final_chi2", summary.final_chi2)
        .Add("iterations", summary.iterations)
        .Add("solve_seconds", summary.solve_seconds)
        .Add("total_seconds", summary.total_seconds)
        .Add("termination", summary.termination)
        .Add("robust", FLAGS_robust)
        .Add("robust_width", robust.width)
        .Add("robust_edges", robust_edges)
        .Add("initial_objective", summary.initial_objective)
        .Add("final_objective", summary.final_objective);
    if (cycle_space) {
      json.Add("loops", cycle.loops)
          .Add("max_loop_residual", cycle.max_loop_residual)
          .Add("cycle_basis", FLAGS_cycle_basis)
          .Add("loop_steps", static_cast<double>(cycle.loop_steps));
    }
    status = cairn::WriteFileAtomically(FLAGS_summary_json, json.ToString() + "\n");
    if (!status.ok()) return Fail(status);
  }
  return 0;
}
