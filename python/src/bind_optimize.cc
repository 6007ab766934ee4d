// cairn.optimize, cairn.optimize_gnc, cairn.optimize_consistent, cairn.optimize_cycle_space,
// cairn.apply_initial_guess and their options and summaries.
#include <algorithm>
#include <string>
#include <utility>
#include <vector>

#include <pybind11/stl.h>

#include "bindings.h"
#include "cairn/solvers/consistent_optimization.h"
#include "cairn/solvers/cycle_basis.h"
#include "cairn/solvers/cycle_space_solver.h"
#include "cairn/solvers/graduated_non_convexity.h"
#include "cairn/solvers/initial_guess.h"
#include "cairn/solvers/optimizer.h"
#include "cairn/solvers/solve_summary.h"
#include "enum_property.h"
#include "errors.h"
#include "fields.h"
#include "graph_handle.h"
#include "numpy_io.h"

namespace cairn {
namespace python {

namespace py = pybind11;

namespace {

using Options = OptimizerOptions;

// cairn.<name>(graph, options): `solve` optimizes the graph in place and reports a Summary;
// `options_default` is how the default options read in the signature.
template <typename SolverOptions, typename Summary>
void DefSolver(py::module_& m, const char* name,
               Status (*solve)(PoseGraph*, const SolverOptions&, Summary*),
               const char* options_default, const char* doc) {
  m.def(
      name,
      [solve](GraphHandle& graph, const SolverOptions& options) {
        Summary summary;
        ThrowIfError(solve(&graph.graph, options, &summary));
        return summary;
      },
      py::arg("graph"), py::arg_v("options", SolverOptions(), options_default), doc);
}

void BindOptimizerOptions(py::module_& m) {
  py::class_<Options> options = OptionsClass<Options>(m, "OptimizerOptions", R"doc(
Options of optimize(); the defaults are the command-line tool's. Keyword arguments set fields:
OptimizerOptions(max_iterations=50, initial_guess="estimates").)doc");
  CAIRN_PY_READWRITE(options, max_iterations, initial_trust_region_radius, num_threads,
                     gradient_tolerance, parameter_tolerance);
  options
      .def_readwrite("align_to_priors", &Options::align_to_priors,
                     "move a composed initial guess onto the absolute priors")
      .def_readwrite("function_tolerance", &Options::function_tolerance,
                     "relative cost change (Ceres)")
      .def_readwrite("verbose", &Options::verbose, "Ceres' per-iteration progress on stdout");
  DefValidate(options, "Raises InvalidArgumentError naming the first field out of range.");
  DefEnumProperty(options, "initial_guess", &Options::initial_guess, &ParseInitialGuess,
                  &InitialGuessName,
                  "where the solve starts: auto (chordal unless the estimates are better), "
                  "estimates, spanning_tree, chordal");
  DefEnumProperty(options, "ordering", &Options::ordering, &ParseOrdering, &OrderingName,
                  "fill-reducing order: auto, ceres, metis");
  DefEnumProperty(options, "minimizer", &Options::minimizer, &ParseMinimizer, &MinimizerName,
                  "auto (cairn's own sparse LM where it applies) or ceres");
  DefEnumProperty(options, "algorithm", &Options::algorithm, &ParseAlgorithm, &AlgorithmName,
                  "lm, gn or dogleg");
  DefEnumProperty(options, "sparse_library", &Options::sparse_library, &ParseSparseLibrary,
                  &SparseLibraryName, "suitesparse or eigen");
}

void BindSummaries(py::module_& m) {
  py::class_<SolveSummary> solve_summary(m, "SolveSummary", R"doc(
What every solver reports. chi2 is g2o's convention (sum of e^T Omega e, twice Ceres' cost),
without robust kernels. `termination`: CONVERGENCE, NO_CONVERGENCE, FAILURE or a solver's own;
`converged` is whether the convergence test fired.)doc");
  CAIRN_PY_READONLY(solve_summary, vertices, factors, components, initial_chi2, final_chi2,
                    iterations, solve_seconds, total_seconds, termination, converged);

  py::class_<IterationRecord> iteration(m, "IterationRecord",
                                        "One minimizer iteration (0: the start).");
  CAIRN_PY_READONLY(iteration, iteration, step_accepted);
  iteration.def_readonly("chi2", &IterationRecord::chi2, "objective after it (robust if kernels)")
      .def_readonly("seconds", &IterationRecord::seconds, "since the solve started");

  py::class_<PriorAlignmentReport> alignment(
      m, "PriorAlignmentReport",
      "How a composed guess was moved onto the priors, per component: rigidly, onto one pose "
      "prior, or translated.");
  CAIRN_PY_READONLY(alignment, rigid, pose, translated);

  py::class_<InitialGuessReport> guess(m, "InitialGuessReport", "Where a solve started.");
  guess.def_property_readonly(
      "used", [](const InitialGuessReport& self) { return InitialGuessName(self.used); },
      "the guess used (what 'auto' chose)");
  CAIRN_PY_READONLY(guess, estimates_chi2, guess_chi2, fallback_reason, aligned, alignment,
                    seconds);

  py::class_<OptimizerSummary, SolveSummary> summary(m, "OptimizerSummary", "What optimize() did.");
  CAIRN_PY_READONLY(summary, rotation_constant_vertices, final_objective, initial_guess, ordering,
                    minimizer, ordering_seconds, build_seconds, preprocessor_seconds,
                    minimizer_seconds, linear_solver_seconds, linear_solves, ceres_report, trace);
  summary
      .def_readonly("constant_vertices", &OptimizerSummary::constant_vertices,
                    "held constant: one gauge vertex per component without priors, and the "
                    "fixed ones")
      .def_readonly("initial_objective", &OptimizerSummary::initial_objective,
                    "sum of rho(chi2) over factors (= chi2 without kernels)")
      .def("__repr__", [](const OptimizerSummary& self) {
        return "<cairn.OptimizerSummary " + self.termination + ", chi2 " +
               std::to_string(self.initial_chi2) + " -> " + std::to_string(self.final_chi2) + ", " +
               std::to_string(self.iterations) + " iterations>";
      });
}

void BindGnc(py::module_& m) {
  py::class_<GncOptions> options = OptionsClass<GncOptions>(m, "GncOptions", R"doc(
Graduated non-convexity over the loop closures (Yang et al., RA-L 2020). Keyword arguments set
fields.)doc");
  CAIRN_PY_READWRITE(options, inlier_probability, mu_factor, max_steps, weight_tolerance,
                     iterations_per_step, refine_kept);
  DefEnumProperty(options, "loss", &GncOptions::loss, &ParseGncLoss, &GncLossName,
                  "tls (truncated least squares) or gm (Geman-McClure)");
  DefEnumProperty(
      options, "start", &GncOptions::start,
      {{GncOptions::Start::kOdometry, "odometry"}, {GncOptions::Start::kEstimates, "estimates"}},
      "odometry (composed along the trusted factors) or estimates");

  py::class_<GncSummary, SolveSummary> summary(m, "GncSummary", "What optimize_gnc() did.");
  summary.def_readonly("weights", &GncSummary::weights, "per factor, its final weight")
      .def_readonly("rejected", &GncSummary::rejected, "factor indices of rejected closures")
      .def_readonly("kept", &GncSummary::kept, "factor indices of kept closures");
  CAIRN_PY_READONLY(summary, steps, final_mu, kept_chi2);

  DefSolver(m, "optimize_gnc", &OptimizeGnc, "GncOptions()",
            "Optimizes in place with graduated non-convexity over the loop closures; odometry and "
            "priors are trusted. Returns a GncSummary naming the rejected closures.");
}

void BindConsistentOptimization(py::module_& m) {
  py::class_<ConsistencyOptions> check =
      OptionsClass<ConsistencyOptions>(m, "ConsistencyOptions", R"doc(
The loop closures' pairwise consistency (loop_closure_consistency.h). Keyword arguments set
fields.)doc");
  CAIRN_PY_READWRITE(check, inlier_probability, max_neighbours, min_support);
  check.def_readwrite("window", &ConsistencyOptions::window,
                      "closures compared when their ends lie within this many odometry steps");
  py::class_<ConsistentOptimizationOptions> options =
      OptionsClass<ConsistentOptimizationOptions>(m, "ConsistentOptimizationOptions", R"doc(
The solve that keeps the consistent loop closures (consistent_optimization.h). Keyword
arguments set fields.)doc");
  CAIRN_PY_READWRITE(options, consistency, admit_probability, map_probability, max_map_checks,
                     max_cluster_check, max_cluster_passes, max_rounds);
  options
      .def_readwrite("pairwise_only", &ConsistentOptimizationOptions::pairwise_only,
                     "keep the loop closures the pairwise check finds supported and solve once "
                     "(no map tests)")
      .def_readwrite("solve", &ConsistentOptimizationOptions::solve,
                     "every solve's OptimizerOptions (the first starts from its initial_guess)");

  py::class_<ConsistencyReport> report(m, "ConsistencyReport", "What the pairwise check found.");
  CAIRN_PY_READONLY(report, supported, unsupported, rejected, unchecked, clusters, pairs,
                    inconsistent_pairs);
  using Summary = ConsistentOptimizationSummary;
  py::class_<Summary, SolveSummary> summary(m, "ConsistentOptimizationSummary",
                                            "What optimize_consistent() did.");
  CAIRN_PY_READONLY(summary, consistency, rounds, kept_chi2);
  summary.def_readonly("kept", &Summary::kept, "factor indices of kept closures")
      .def_readonly("rejected", &Summary::rejected, "factor indices of rejected closures");

  DefSolver(m, "optimize_consistent", &OptimizeRejectingInconsistent,
            "ConsistentOptimizationOptions()",
            "Optimizes in place keeping the loop closures that are consistent with each other and "
            "with the map (the tool's --robust=auto). Returns a ConsistentOptimizationSummary "
            "naming the rejected closures.");
}

void BindPathEquation(py::module_& m) {
  py::class_<PathEquation>(m, "PathEquation", R"doc(
A hard equation of the cycle-space solver: the composed relative pose from vertex `from_id` to
vertex `to_id` must equal `reference` (the vertices' ambient layout: 3 values SE2, 7 SE3).)doc")
      .def(py::init([](VertexId from_id, VertexId to_id, const py::handle& reference) {
             const std::vector<double> values = FlatValues(reference, "reference");
             PoseKindOfSize(values.size(), "reference");
             PathEquation equation;
             equation.from = from_id;
             equation.to = to_id;
             std::copy(values.begin(), values.end(), equation.reference.begin());
             return equation;
           }),
           py::arg("from_id"), py::arg("to_id"), py::arg("reference"),
           "X_from^-1 X_to = reference, held exactly.")
      .def_readonly("from_id", &PathEquation::from)
      .def_readonly("to_id", &PathEquation::to)
      .def_property_readonly(
          "reference",
          [](const PathEquation& self) {
            return NewArray(self.reference.data(), kMaxVertexAmbientSize, 0);
          },
          "7 values; an SE2 equation uses the first 3");
}

void BindCycleSpace(py::module_& m) {
  BindPathEquation(m);
  using CycleOptions = CycleSolverOptions;
  py::class_<CycleOptions> options = OptionsClass<CycleOptions>(m, "CycleSolverOptions", R"doc(
The cycle-space solver (Kelly & Unnikrishnan): one variable per relative-pose factor, hard loop
equations. Keyword arguments set fields.)doc");
  CAIRN_PY_READWRITE(options, line_search, max_iterations, max_inner_iterations,
                     constraint_tolerance, function_tolerance, stall_tolerance,
                     max_reduced_products, max_reduced_nonzeros);
  options.def_readwrite("path_equations", &CycleOptions::path_equations,
                        "list of PathEquation (assign a whole list: the getter returns a copy)");
  DefEnumProperty(options, "method", &CycleOptions::method, &ParseCycleMethod, &CycleMethodName,
                  "lagrange or augmented_lagrangian");
  DefEnumProperty(options, "basis", &CycleOptions::basis, &ParseCycleBasisKind, &CycleBasisKindName,
                  "the loops enforced (cycle_basis.h names)");
  DefEnumProperty(options, "start", &CycleOptions::start,
                  {{CycleOptions::Start::kMeasurements, "measurements"},
                   {CycleOptions::Start::kEstimates, "estimates"}},
                  "edge relative poses start at the measurements or at the estimates");

  py::class_<CycleSolverSummary, SolveSummary> summary(m, "CycleSolverSummary",
                                                       "What optimize_cycle_space() did.");
  CAIRN_PY_READONLY(summary, edges, loops, path_equations, loop_steps, reduced_nonzeros,
                    inner_iterations, line_search_steps, second_order_corrections,
                    merit_evaluations, line_search_seconds, edge_chi2, max_loop_residual,
                    basis_seconds);

  DefSolver(m, "optimize_cycle_space", &OptimizeCycleSpace, "CycleSolverOptions()",
            "Optimizes in place in cycle space (EDGE_SE2 / EDGE_SE3:QUAT graphs without priors or "
            "robust kernels).");
}

}  // namespace

void BindOptimize(py::module_& m) {
  BindOptimizerOptions(m);
  BindSummaries(m);
  DefSolver(m, "optimize", &Optimize, "OptimizerOptions()",
            "Optimizes the graph's estimates in place (sparse Levenberg-Marquardt on the vertices' "
            "manifolds, the gauge fixed per component) and returns an OptimizerSummary. Raises "
            "without touching the graph on invalid options or a graph it cannot solve.");
  m.def(
      "apply_initial_guess",
      [](GraphHandle& graph, const std::string& guess, bool align_to_priors) {
        InitialGuess parsed;
        ThrowIfError(ParseInitialGuess(guess, &parsed).WithPrefix("guess"));
        InitialGuessReport report;
        ThrowIfError(ApplyInitialGuess(parsed, align_to_priors, &graph.graph, &report));
        return report;
      },
      py::arg("graph"), py::arg("guess") = "chordal", py::arg("align_to_priors") = true,
      "Replaces the estimates by an initial guess: estimates, spanning_tree, chordal or auto.");
  BindGnc(m);
  BindConsistentOptimization(m);
  BindCycleSpace(m);
}

}  // namespace python
}  // namespace cairn
