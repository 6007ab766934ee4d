// cairn_optimize: reads a pose graph (g2o or TORO), optimizes it, prints a summary and writes
// the result. Without --input it optimizes an embedded default: a simulated noisy sphere.
// Exit codes: 0 converged, 1 error, 3 (cli::kNoConvergenceExitCode) the solver stopped without
// converging, outputs written (0 with --allow_no_convergence).
//
//   cairn_optimize --input=sphere2500.g2o --output=out.g2o --summary_json=summary.json
#include <cstdio>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include <gflags/gflags.h>

#include "cairn/cli/factors.h"
#include "cairn/cli/failure.h"
#include "cairn/cli/json_output.h"
#include "cairn/cli/list_flags.h"
#include "cairn/cli/output_paths.h"
#include "cairn/cli/startup.h"
#include "cairn/cli/timers.h"
#include "cairn/core/graph_io.h"
#include "cairn/core/robust_kernel.h"
#include "cairn/hierarchy/hierarchical_solve.h"
#include "cairn/solvers/consistent_optimization.h"
#include "cairn/solvers/covariance.h"
#include "cairn/solvers/covariance_io.h"
#include "cairn/solvers/cycle_space_solver.h"
#include "cairn/solvers/graduated_non_convexity.h"
#include "cairn/solvers/initial_guess.h"
#include "cairn/solvers/optimizer.h"
#include "cairn/solvers/prior_alignment.h"
#include "cairn/toolkit/graph_plot.h"
#include "cairn/toolkit/kitti_trajectory.h"
#include "cairn/toolkit/simulation.h"
#include "cairn/toolkit/svg_plot.h"
#include "cairn/toolkit/trajectory.h"

DEFINE_string(input, "", "graph file (.g2o or .graph); empty: a simulated sphere");
DEFINE_string(output, "", "where to write the optimized graph (g2o format)");
DEFINE_string(output_tum, "",
              "where to write the optimized poses as a TUM trajectory (timestamp = vertex id)");
DEFINE_string(output_kitti, "",
              "where to write the optimized poses in the KITTI format (12 numbers a line, in id "
              "order; SE2 at z = 0)");
DEFINE_bool(allow_no_convergence, false,
            "exit 0 when the solver stops without converging (e.g. at --max_iterations); without "
            "it such a run exits 3, after writing its outputs");
DEFINE_string(format, "auto", "input format: auto (from the extension), g2o, toro");
DEFINE_string(plugins, "",
              "factor plugins to load before reading the input, comma-separated shared libraries "
              "(a.so,b.so) exporting cairn_factor_plugin (cairn/core/factor_plugin.h)");
DEFINE_string(init, "auto",
              "initial guess: auto (chordal, unless the file's vertices already have the lower "
              "chi2), file (the file's vertices), spanning_tree (compose measurements along a BFS "
              "tree from each component's gauge vertex) or chordal (chordal rotation averaging, "
              "then translations); edges-only files get spanning_tree under 'file'");
DEFINE_bool(
    align_to_priors, true,
    "after a spanning_tree or chordal guess (or an edges-only file), move each component rigidly "
    "onto its absolute priors (those guesses start at the gauge vertex's pose, wherever the "
    "priors are)");
DEFINE_int32(max_iterations, 100, "maximum solver iterations");
DEFINE_string(
    solver, "lm",
    "lm (Levenberg-Marquardt), gn (Gauss-Newton), dogleg, cycle (cycle space: edge relative poses "
    "with hard loop equations, cairn/solvers/cycle_space_solver.h), hierarchical (HOG-Man "
    "hierarchy built and optimized top-down, see --hierarchy_final_pass)");
DEFINE_string(cycle_method, "lagrange",
              "--solver=cycle: lagrange (constrained Gauss-Newton) or augmented_lagrangian");
DEFINE_string(cycle_basis, "short",
              "--solver=cycle: the loops enforced, short (shortest paths, sparse reduced system) "
              "or fundamental (spanning-tree paths)");
DEFINE_bool(
    hierarchy_final_pass, true,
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
              "write an SVG of the graph before (initial guess, grey) and after optimization; "
              "with --robust=gnc_*/auto or --reject_inconsistent the rejected loop closures "
              "dashed in red");
DEFINE_string(plot_view, "xy", "--plot's view: xy (top-down) or xz (side view)");
DEFINE_bool(reject_inconsistent, false,
            "keep the loop closures the pairwise consistency check finds supported by others "
            "(after PCM) and solve once; --robust=auto goes on to test the rest against the map");
DEFINE_string(
    robust, "none",
    "robust kernel on the loop closures (binary edges between non-consecutive ids): none, huber, "
    "cauchy, tukey, dcs; or graduated non-convexity over them: gnc_tls (truncated least "
    "squares), gnc_gm (Geman-McClure), which with --init=auto start from the odometry alone; or "
    "auto: the loop closures' pairwise consistency (relative poses between poses; landmark "
    "observations and priors are trusted), then a solve of the consistent ones "
    "(cairn/solvers/consistent_optimization.h)");
DEFINE_double(robust_width, cairn::RobustKernel().width,
              "the kernel's width in whitened-error units (sqrt of an edge's chi2), "
              "cairn/core/robust_kernel.h");
DEFINE_string(
    covariances, "",
    "write the optimized vertices' marginal covariances (world-frame perturbation, relative to the "
    "gauge) as JSON to this path");
DEFINE_string(covariance_vertices, "", "comma-separated vertex ids for --covariances; empty: all");
DEFINE_string(covariance_pairs, "",
              "comma-separated vertex pairs i:j whose joint covariance --covariances also writes "
              "(\"pairs\"), e.g. to gate a loop closure between i and j");
DEFINE_string(minimizer, "auto",
              "who iterates: auto (cairn's own sparse Levenberg-Marquardt where it applies: no "
              "robust kernel, lm or gn, suitesparse, ordering auto or metis, --threads=1, not "
              "--verbose; "
              "otherwise Ceres) or ceres (always ceres::Solve)");
DEFINE_string(ordering, "auto",
              "fill-reducing order of the sparse Cholesky: auto (AMD, or METIS nested dissection "
              "where it pays and has fewer flops), ceres (Ceres' own AMD) or metis (always "
              "nested dissection); only --sparse_library=suitesparse takes an order");

namespace {

using cairn::cli::Fail;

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

// --init's guess; "file" is the library's "estimates".
cairn::Status ParseInit(cairn::InitialGuess* guess) {
  return cairn::ParseInitialGuess(FLAGS_init == "file" ? "estimates" : FLAGS_init, guess)
      .WithPrefix("--init");
}

// Applies --init and --align_to_priors. An edges-only file's vertices were composed along a
// spanning tree when it was read, so they are aligned as a composed guess is.
cairn::Status Initialize(cairn::InitialGuess guess, bool vertices_from_factors,
                         cairn::PoseGraph* graph, cairn::InitialGuessReport* report) {
  CAIRN_RETURN_IF_ERROR(cairn::ApplyInitialGuess(guess, FLAGS_align_to_priors, graph, report));
  if (FLAGS_align_to_priors && vertices_from_factors &&
      report->used == cairn::InitialGuess::kEstimates) {
    CAIRN_RETURN_IF_ERROR(cairn::AlignToAbsolutePriors(graph, &report->alignment));
    report->aligned = true;
  }
  return cairn::Status::Ok();
}

// --covariance_pairs: "3:250, 7:9" -> {(3, 250), (7, 9)}.
cairn::Status ParsePairs(const std::string& list,
                         std::vector<std::pair<cairn::VertexId, cairn::VertexId>>* pairs) {
  for (const std::string& item : cairn::cli::SplitList(list)) {
    const size_t colon = item.find(':');
    std::vector<int64_t> ids;
    const cairn::Status status =
        colon == std::string::npos
            ? cairn::Status::InvalidArgument("'" + item + "' is not i:j")
            : cairn::cli::ParseIntegerList(
                  "covariance_pairs", item.substr(0, colon) + "," + item.substr(colon + 1), &ids);
    if (!status.ok() || ids.size() != 2) {
      return cairn::Status::InvalidArgument("--covariance_pairs: '" + item +
                                            "' is not a pair i:j of vertex ids");
    }
    pairs->emplace_back(ids[0], ids[1]);
  }
  return cairn::Status::Ok();
}

// --covariances: the marginals of `ids` and the joint blocks of `pairs`, with progress on stderr
// once a run has taken more than two seconds.
cairn::Status ComputeCovariances(
    const cairn::PoseGraph& graph, const std::vector<cairn::VertexId>& ids,
    const std::vector<std::pair<cairn::VertexId, cairn::VertexId>>& pairs,
    std::vector<cairn::VertexCovariance>* covariances, std::vector<cairn::JointCovariance>* joint,
    cairn::CovarianceReport* report) {
  const cairn::cli::WallTimer timer;
  cairn::CovarianceOptions options;
  options.progress = [&timer](const std::string& stage, double fraction) {
    if (timer.Seconds() > 2.0) {
      std::fprintf(stderr, "covariances: %s (%.0f%%, %.1f s)\n", stage.c_str(), 100 * fraction,
                   timer.Seconds());
    }
  };
  CAIRN_RETURN_IF_ERROR(
      cairn::ComputeCovariances(graph, ids, pairs, options, covariances, joint, report));
  report->seconds = timer.Seconds();
  return cairn::Status::Ok();
}

// --plot: the initial guess (grey) under the optimized graph, in one SVG.
cairn::Status WritePlot(const cairn::PoseGraph& before, const cairn::PoseGraph& after,
                        const std::string& name, const std::string& init,
                        const cairn::OptimizerSummary& summary, const std::vector<size_t>* rejected,
                        cairn::PlotOptions options, cairn::AtomicFileSet* outputs) {
  cairn::GraphPlotSources sources;
  sources.estimate = &after;
  sources.rejected_factors = rejected;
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
  return cairn::WriteSvgPlot(layers, options, FLAGS_plot, outputs);
}

// A robust solver's summary as the fields the vertex-space one prints: what it minimized is the
// kept factors' chi2.
void FillFromRobustSummary(const cairn::SolveSummary& robust, double kept_chi2,
                           cairn::OptimizerSummary* summary) {
  static_cast<cairn::SolveSummary&>(*summary) = robust;
  summary->initial_objective = robust.initial_chi2;
  summary->final_objective = kept_chi2;
  summary->minimizer = "cairn";
}

// --robust=gnc_tls|gnc_gm: GNC over the loop closures.
cairn::Status OptimizeWithGnc(cairn::GncOptions::Loss loss, bool from_odometry,
                              cairn::PoseGraph* graph, cairn::OptimizerSummary* summary,
                              cairn::GncSummary* gnc) {
  cairn::GncOptions options;
  options.loss = loss;
  options.start =
      from_odometry ? cairn::GncOptions::Start::kOdometry : cairn::GncOptions::Start::kEstimates;
  CAIRN_RETURN_IF_ERROR(cairn::OptimizeGnc(graph, options, gnc));
  FillFromRobustSummary(*gnc, gnc->kept_chi2, summary);
  return cairn::Status::Ok();
}

// --robust=auto and --reject_inconsistent (the pairwise check alone): consistency-checked loop
// closures. `solve`: the flags' options; the first solve starts from `initial_guess`.
cairn::Status OptimizeConsistently(const cairn::OptimizerOptions& solve,
                                   cairn::InitialGuess initial_guess, cairn::PoseGraph* graph,
                                   cairn::OptimizerSummary* summary,
                                   cairn::ConsistentOptimizationSummary* consistent) {
  cairn::ConsistentOptimizationOptions options;
  options.pairwise_only = FLAGS_reject_inconsistent;
  options.solve = solve;
  options.solve.initial_guess = initial_guess;
  CAIRN_RETURN_IF_ERROR(cairn::OptimizeRejectingInconsistent(graph, options, consistent));
  FillFromRobustSummary(*consistent, consistent->kept_chi2, summary);
  return cairn::Status::Ok();
}

// --solver=cycle: the cycle-space solver; its summary fills the fields the vertex-space one prints.
cairn::Status OptimizeInCycleSpace(cairn::PoseGraph* graph, int max_iterations,
                                   cairn::OptimizerSummary* summary,
                                   cairn::CycleSolverSummary* cycle) {
  cairn::CycleSolverOptions options;
  options.max_iterations = max_iterations;
  CAIRN_RETURN_IF_ERROR(cairn::ParseCycleMethod(FLAGS_cycle_method, &options.method));
  CAIRN_RETURN_IF_ERROR(cairn::ParseCycleBasisKind(FLAGS_cycle_basis, &options.basis));
  CAIRN_RETURN_IF_ERROR(cairn::OptimizeCycleSpace(graph, options, cycle));
  if (cycle->termination ==
      "FAILURE") {  // as the vertex-space solvers: no output from a failed solve
    return cairn::Status::Internal("cycle-space solver failed after " +
                                   std::to_string(cycle->iterations) +
                                   " iterations (non-finite step or no decrease along it)");
  }
  static_cast<cairn::SolveSummary&>(*summary) = *cycle;  // what every solver reports
  summary->initial_objective = cycle->initial_chi2;      // no robust kernels in cycle space
  summary->final_objective = cycle->final_chi2;
  return cairn::Status::Ok();
}

// Before any work: what --output_tum and --output_kitti need of the graph, so that a run which
// cannot write them writes nothing. TUM timestamps are the ids as doubles, exact up to 2^53.
cairn::Status CheckTrajectoryOutputs(const cairn::PoseGraph& graph) {
  if (FLAGS_output_tum.empty() && FLAGS_output_kitti.empty()) return cairn::Status::Ok();
  const cairn::Trajectory trajectory = cairn::TrajectoryFromGraph(graph);
  if (trajectory.poses.empty()) {
    return cairn::Status::InvalidArgument(
        std::string(FLAGS_output_tum.empty() ? "--output_kitti" : "--output_tum") +
        ": the graph has no pose vertices (VERTEX_SE2, VERTEX_SE3:QUAT)");
  }
  for (const cairn::StampedPose& pose : trajectory.poses) {
    if (!FLAGS_output_tum.empty() && !cairn::IsExactTimestampId(pose.id)) {
      return cairn::Status::InvalidArgument(
          "--output_tum: vertex id " + std::to_string(pose.id) +
          " is beyond 2^53, where its TUM timestamp (a double) cannot hold it exactly");
    }
  }
  return cairn::Status::Ok();
}

// Before any work: the vertices --covariance_vertices and --covariance_pairs name are poses of
// the graph (the covariances are computed, and written, last).
cairn::Status CheckCovarianceVertices(
    const cairn::PoseGraph& graph, const std::vector<cairn::VertexId>& ids,
    const std::vector<std::pair<cairn::VertexId, cairn::VertexId>>& pairs) {
  std::vector<std::pair<const char*, cairn::VertexId>> named;
  for (const cairn::VertexId id : ids) named.emplace_back("--covariance_vertices", id);
  for (const auto& [first, second] : pairs) {
    named.emplace_back("--covariance_pairs", first);
    named.emplace_back("--covariance_pairs", second);
  }
  for (const auto& [flag, id] : named) {
    const cairn::Vertex* vertex = graph.FindVertex(id);
    if (vertex == nullptr) {
      return cairn::Status::NotFound(std::string(flag) + ": the graph has no vertex " +
                                     std::to_string(id));
    }
    cairn::VertexKind kind;
    if (!cairn::PoseKindOfTag(vertex->tag, &kind)) {
      return cairn::Status::InvalidArgument(std::string(flag) + ": vertex " + std::to_string(id) +
                                            " is " + vertex->tag + ", not a pose");
    }
  }
  return cairn::Status::Ok();
}

// --output_tum, --output_kitti: the optimized pose vertices in id order (trajectory.h).
cairn::Status WriteTrajectories(const cairn::PoseGraph& graph, cairn::AtomicFileSet* outputs) {
  if (FLAGS_output_tum.empty() && FLAGS_output_kitti.empty()) return cairn::Status::Ok();
  const cairn::Trajectory trajectory = cairn::TrajectoryFromGraph(graph);
  if (!FLAGS_output_tum.empty()) {
    CAIRN_RETURN_IF_ERROR(cairn::WriteTum(FLAGS_output_tum, trajectory, outputs));
  }
  return FLAGS_output_kitti.empty() ? cairn::Status::Ok()
                                    : cairn::WriteKitti(FLAGS_output_kitti, trajectory, outputs);
}

int Main(int argc, char** argv) {
  cairn::cli::Start(
      "optimize a pose graph: cairn_optimize --input=FILE --output=FILE\n"
      "exit codes: 0 converged, 1 error, 3 the solver stopped without converging (outputs "
      "written; 0 with --allow_no_convergence)",
      &argc, &argv);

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
  if (status.ok() && cycle_space)
    status = cairn::ParseCycleBasisKind(FLAGS_cycle_basis, &cycle_basis);
  if (status.ok() && hierarchical && FLAGS_robust != "none") {
    status = cairn::Status::InvalidArgument(
        "--solver=hierarchical does not take --robust (its top-down result is judged by "
        "plain chi2)");
  }
  cairn::InitialGuess init;
  if (status.ok()) status = ParseInit(&init);
  // The guess is applied below (the plot shows it); the solve starts from it.
  options.initial_guess = cairn::InitialGuess::kEstimates;
  if (status.ok())
    status = cairn::ParseSparseLibrary(FLAGS_sparse_library, &options.sparse_library);
  if (status.ok())
    status = cairn::ParseOrdering(FLAGS_ordering, &options.ordering).WithPrefix("--ordering");
  if (status.ok())
    status = cairn::ParseMinimizer(FLAGS_minimizer, &options.minimizer).WithPrefix("--minimizer");
  if (status.ok()) status = options.Validate();
  cairn::PlotOptions plot_options;
  if (status.ok()) status = cairn::ParsePlotView(FLAGS_plot_view, &plot_options.view);
  cairn::RobustKernel robust;
  robust.width = FLAGS_robust_width;
  const bool gnc = FLAGS_robust.rfind("gnc_", 0) == 0;
  const bool consistent = FLAGS_robust == "auto" || FLAGS_reject_inconsistent;
  const std::string robust_mode =
      FLAGS_reject_inconsistent ? "--reject_inconsistent" : "--robust=" + FLAGS_robust;
  if (status.ok() && FLAGS_reject_inconsistent && FLAGS_robust != "none") {
    status = cairn::Status::InvalidArgument(
        "--reject_inconsistent takes no --robust (--robust=auto runs the same check, then tests "
        "the closures against the map)");
  }
  cairn::GncOptions::Loss gnc_loss = cairn::GncOptions::Loss::kTruncatedLeastSquares;
  if (status.ok() && gnc)
    status = cairn::ParseGncLoss(FLAGS_robust.substr(4), &gnc_loss).WithPrefix("--robust");
  if (status.ok() && (gnc || consistent)) {
    // Both run their own solves with cairn's minimizer (graduated_non_convexity.h,
    // consistent_optimization.h).
    if (FLAGS_solver != "lm" || FLAGS_minimizer != "auto" ||
        FLAGS_sparse_library != "suitesparse" || FLAGS_ordering != "auto") {
      status = cairn::Status::InvalidArgument(
          robust_mode +
          " runs its own solves with cairn's minimizer: it takes no --solver, --minimizer, "
          "--sparse_library or --ordering");
    }
  } else if (status.ok()) {
    status = cairn::ParseRobustKernelType(FLAGS_robust, &robust.type);
  }
  if (status.ok()) status = robust.Validate().WithPrefix("--robust_width");
  std::vector<cairn::VertexId> covariance_ids;
  if (status.ok()) {
    status = cairn::cli::ParseIntegerList("covariance_vertices", FLAGS_covariance_vertices,
                                          &covariance_ids);
  }
  std::vector<std::pair<cairn::VertexId, cairn::VertexId>> covariance_pairs;
  if (status.ok()) status = ParsePairs(FLAGS_covariance_pairs, &covariance_pairs);
  if (status.ok() && FLAGS_covariances.empty() && !covariance_pairs.empty()) {
    status = cairn::Status::InvalidArgument(
        "--covariance_pairs needs --covariances (the file they go to)");
  }
  if (status.ok()) {
    status = cairn::cli::CheckOutputs({{"output", FLAGS_output},
                                       {"summary_json", FLAGS_summary_json},
                                       {"output_tum", FLAGS_output_tum},
                                       {"output_kitti", FLAGS_output_kitti},
                                       {"plot", FLAGS_plot},
                                       {"covariances", FLAGS_covariances}});
  }
  if (status.ok()) {  // --output may be --input: optimizing a file in place
    status = cairn::cli::CheckOutputsAreNotInputs({{"summary_json", FLAGS_summary_json},
                                                   {"output_tum", FLAGS_output_tum},
                                                   {"output_kitti", FLAGS_output_kitti},
                                                   {"plot", FLAGS_plot},
                                                   {"covariances", FLAGS_covariances}},
                                                  {{"input", FLAGS_input}});
  }
  if (!status.ok()) return Fail(status);

  cairn::FactorRegistry registry;
  status = cairn::cli::RegisterFactors(FLAGS_plugins, &registry);
  if (!status.ok()) return Fail(status);
  cairn::PoseGraph graph(&registry);
  cairn::ReadReport report;
  std::string name;
  status = LoadGraph(&graph, &report, &name);
  if (status.ok()) status = CheckTrajectoryOutputs(graph);
  if (status.ok()) status = CheckCovarianceVertices(graph, covariance_ids, covariance_pairs);
  if (!status.ok()) return Fail(status);
  int robust_edges = 0;
  if (robust.type != cairn::RobustKernel::Type::kNone) {
    status = cairn::SetLoopClosureRobustKernels(robust, &graph, &robust_edges);
    if (!status.ok()) return Fail(status);
  }
  const cairn::cli::WallTimer init_timer;
  cairn::InitialGuessReport guess;
  // GNC with --init=auto composes its own start along the odometry (the chordal guess would go
  // through the outliers).
  // --robust=auto (and --reject_inconsistent) with --init=auto solves the consistent closures
  // from their own chordal guess.
  const bool gnc_from_odometry = gnc && init == cairn::InitialGuess::kAuto;
  const bool own_guess = gnc_from_odometry || (consistent && init == cairn::InitialGuess::kAuto);
  status = own_guess ? cairn::Status::Ok()
                     : Initialize(init, report.vertices_from_factors, &graph, &guess);
  if (!status.ok()) return Fail(status);
  const cairn::PriorAlignmentReport& aligned = guess.alignment;
  const int aligned_components = aligned.rigid + aligned.pose + aligned.translated;
  // With its own guess the solver starts from the odometry (GNC) or from the chordal guess of
  // the consistent closures (auto).
  const std::string init_used =
      own_guess ? (gnc ? "odometry (gnc)" : "consistent closures' chordal")
      : guess.used == cairn::InitialGuess::kEstimates ? "file"
                                                      : cairn::InitialGuessName(guess.used);
  const double init_seconds = init_timer.Seconds();
  // The plot's "before" is the optimizer's starting point, i.e. after --init.
  std::unique_ptr<cairn::PoseGraph> before;
  if (!FLAGS_plot.empty()) before = std::make_unique<cairn::PoseGraph>(graph);

  cairn::OptimizerSummary summary;
  cairn::internal::HierarchicalSolveReport hierarchy;
  cairn::CycleSolverSummary cycle;
  cairn::GncSummary gnc_summary;
  cairn::ConsistentOptimizationSummary consistent_summary;
  status = cycle_space ? OptimizeInCycleSpace(&graph, FLAGS_max_iterations, &summary, &cycle)
           : gnc ? OptimizeWithGnc(gnc_loss, gnc_from_odometry, &graph, &summary, &gnc_summary)
           : consistent   ? OptimizeConsistently(options,
                                               own_guess ? cairn::InitialGuess::kAuto
                                                           : cairn::InitialGuess::kEstimates,
                                                 &graph, &summary, &consistent_summary)
           : hierarchical ? cairn::internal::SolveHierarchical(options, FLAGS_hierarchy_final_pass,
                                                               &graph, &summary, &hierarchy)
                          : cairn::Optimize(&graph, options, &summary);
  if (!status.ok()) return Fail(status);
  // Every output is staged, then all are published at the end, or none (atomic_file.h).
  cairn::AtomicFileSet outputs;
  if (!FLAGS_output.empty()) {
    status = cairn::WriteG2o(graph, FLAGS_output, &outputs);
    if (!status.ok()) return Fail(status);
  }
  status = WriteTrajectories(graph, &outputs);
  if (!status.ok()) return Fail(status);
  std::vector<cairn::VertexCovariance> covariances;
  std::vector<cairn::JointCovariance> joint;
  cairn::CovarianceReport covariance_report;
  if (!FLAGS_covariances.empty()) {
    status = ComputeCovariances(graph, covariance_ids, covariance_pairs, &covariances, &joint,
                                &covariance_report);
    if (status.ok())
      status = cairn::WriteCovariancesJson(covariances, joint, summary.converged, FLAGS_covariances,
                                           &outputs);
    if (!status.ok()) return Fail(status);
  }
  if (before != nullptr) {
    const bool tree = report.vertices_from_factors && init_used == "file";
    const std::vector<size_t>* rejected = gnc          ? &gnc_summary.rejected
                                          : consistent ? &consistent_summary.rejected
                                                       : nullptr;
    status = WritePlot(*before, graph, name, tree ? "spanning_tree" : init_used, summary, rejected,
                       plot_options, &outputs);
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
  if (report.skipped_lines > 0)
    std::printf("skipped lines    %d (unknown tags)\n", report.skipped_lines);
  std::printf("init             %s%s%s, %.4f s\n", FLAGS_init.c_str(),
              FLAGS_init == "auto" ? (" -> " + init_used).c_str() : "",
              report.vertices_from_factors && init_used == "file"
                  ? " (no vertices in the file: spanning tree)"
                  : "",
              init_seconds);
  if (own_guess) {
    // No guess of the tool's: the solver makes its own (init_used).
  } else if (init == cairn::InitialGuess::kAuto && guess.used == cairn::InitialGuess::kChordal) {
    std::printf("init chi2        file %.10g, chordal %.10g (kept)\n", guess.estimates_chi2,
                guess.guess_chi2);
  } else if (init == cairn::InitialGuess::kAuto) {
    std::printf("init chi2        file %.10g, file kept: %s\n", guess.estimates_chi2,
                guess.fallback_reason.c_str());
  }
  if (aligned_components > 0) {
    std::printf(
        "aligned to priors %d components (%d rigid fit, %d one pose prior, %d translated)\n",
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
    std::printf("hierarchy        %s, level-0 chi2 top-down %.10g%s, final level-0 pass %s\n",
                hierarchy.levels.c_str(), hierarchy.top_down_chi2,
                hierarchy.top_down_kept ? "" : " (above the input's: discarded, input kept)",
                FLAGS_hierarchy_final_pass ? "on (lm)" : "off");
  }
  if (gnc) {
    std::printf("gnc              %s from %s: %d steps, %zu loop closures kept, %zu rejected\n",
                FLAGS_robust.c_str(), gnc_from_odometry ? "the odometry" : "--init",
                gnc_summary.steps, gnc_summary.kept.size(), gnc_summary.rejected.size());
    std::printf("kept chi2        %.10g (the factors GNC keeps)\n", gnc_summary.kept_chi2);
  }
  if (consistent) {
    const cairn::ConsistencyReport& check = consistent_summary.consistency;
    std::printf(
        "consistency      %lld pairs compared, %lld inconsistent; %zu loop closures "
        "supported, %zu rejected; %d more solves\n",
        static_cast<long long>(check.pairs), static_cast<long long>(check.inconsistent_pairs),
        check.supported.size(), check.rejected.size(), consistent_summary.rounds);
    std::printf("loop closures    %zu kept, %zu rejected; kept chi2 %.10g\n",
                consistent_summary.kept.size(), consistent_summary.rejected.size(),
                consistent_summary.kept_chi2);
  }
  if (robust_edges > 0) {
    std::printf("robust kernel    %s, width %g, on %d loop closures\n", FLAGS_robust.c_str(),
                robust.width, robust_edges);
    std::printf("objective        %.10g -> %.10g (robustified; chi2 below is without kernels)\n",
                summary.initial_objective, summary.final_objective);
  }
  std::printf("initial chi2     %.10g\n", summary.initial_chi2);
  std::printf("final chi2       %.10g\n", summary.final_chi2);
  std::printf("iterations       %d\n", summary.iterations);
  std::printf("termination      %s\n", summary.termination.c_str());
  if (!cycle_space && !hierarchical && !gnc && !consistent) {
    std::printf("ordering         %s\n", summary.ordering.c_str());
    std::printf("minimizer        %s\n", summary.minimizer.c_str());
  }
  std::printf("solve seconds    %.4f\n", summary.solve_seconds);
  std::printf("total seconds    %.4f\n", summary.total_seconds);
  if (!FLAGS_output.empty()) std::printf("output           %s\n", FLAGS_output.c_str());
  if (!FLAGS_output_tum.empty()) std::printf("output tum       %s\n", FLAGS_output_tum.c_str());
  if (!FLAGS_output_kitti.empty()) std::printf("output kitti     %s\n", FLAGS_output_kitti.c_str());
  if (!FLAGS_plot.empty()) std::printf("plot             %s\n", FLAGS_plot.c_str());
  if (!FLAGS_covariances.empty()) {
    std::printf("covariances      %s (%zu vertices, %zu pairs), %.3f s (%s order)\n",
                FLAGS_covariances.c_str(), covariances.size(), joint.size(),
                covariance_report.seconds, covariance_report.ordering.c_str());
  }
  if (FLAGS_verbose) std::printf("%s\n", summary.ceres_report.c_str());

  // The graph, the initial guess, the solve.
  cairn::cli::Json json = {{"input", name},
                           {"vertices", summary.vertices},
                           {"edges", summary.factors},
                           {"components", summary.components},
                           {"repaired_information", report.repaired_information}};
  json.update({{"init", FLAGS_init},
               {"init_used", init_used},
               {"init_seconds", init_seconds},
               {"aligned_to_priors", aligned_components}});
  json["solver"] = solver;
  if (init == cairn::InitialGuess::kAuto) {
    json["file_chi2"] = guess.estimates_chi2;
    if (!guess.fallback_reason.empty()) json["init_fallback_reason"] = guess.fallback_reason;
  }
  json.update(CAIRN_CLI_JSON_OF(summary, initial_chi2, final_chi2, iterations, solve_seconds,
                                total_seconds, termination, converged, ordering, minimizer));
  if (!FLAGS_covariances.empty()) json["covariance_seconds"] = covariance_report.seconds;
  json.update(
      {{"robust", FLAGS_robust}, {"robust_width", robust.width}, {"robust_edges", robust_edges}});
  json.update(CAIRN_CLI_JSON_OF(summary, initial_objective, final_objective));
  if (gnc) {
    json.update({{"gnc_steps", gnc_summary.steps},
                 {"kept_chi2", gnc_summary.kept_chi2},
                 {"kept_closures", gnc_summary.kept.size()},
                 {"rejected_factors", gnc_summary.rejected}});
  }
  if (consistent) {
    json.update({{"reject_inconsistent", FLAGS_reject_inconsistent},
                 {"consistency_pairs", consistent_summary.consistency.pairs},
                 {"inconsistent_pairs", consistent_summary.consistency.inconsistent_pairs},
                 {"kept_chi2", consistent_summary.kept_chi2},
                 {"kept_closures", consistent_summary.kept.size()},
                 {"rejected_factors", consistent_summary.rejected}});
  }
  if (cycle_space) {
    json.update({{"loops", cycle.loops},
                 {"max_loop_residual", cycle.max_loop_residual},
                 {"cycle_basis", FLAGS_cycle_basis},
                 {"loop_steps", cycle.loop_steps}});
  }
  if (hierarchical) {
    json.update({{"hierarchy_levels", hierarchy.levels},
                 {"top_down_chi2", hierarchy.top_down_chi2},
                 {"top_down_kept", hierarchy.top_down_kept}});
  }
  status = cairn::cli::WriteJson(FLAGS_summary_json, json, &outputs);
  if (status.ok()) status = outputs.Commit();
  if (!status.ok()) return Fail(status);
  if (!summary.converged && !FLAGS_allow_no_convergence) {
    std::fprintf(stderr,
                 "%s: the solver stopped without converging (%s after %d iterations); "
                 "the outputs hold the best estimate reached (--allow_no_convergence exits 0)\n",
                 gflags::ProgramInvocationShortName(), summary.termination.c_str(),
                 summary.iterations);
    return cairn::cli::kNoConvergenceExitCode;
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) { return cairn::cli::RunGuarded(Main, argc, argv); }
