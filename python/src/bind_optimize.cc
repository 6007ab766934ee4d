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
  options
      .def_readwrite("align_to_priors", &Options::align_to_priors,
                     "move a composed initial guess onto the absolute priors")
      .def_readwrite("max_iterations", &Options::max_iterations)
      .def_readwrite("initial_trust_region_radius", &Options::initial_trust_region_radius)
      .def_readwrite("num_threads", &Options::num_threads)
      .def_readwrite("function_tolerance", &Options::function_tolerance,
                     "relative cost change (Ceres)")
      .def_readwrite("gradient_tolerance", &Options::gradient_tolerance)
      .def_readwrite("parameter_tolerance", &Options::parameter_tolerance)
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
  py::class_<SolveSummary>(m, "SolveSummary", R"doc(
What every solver reports. chi2 is g2o's convention (sum of e^T Omega e, twice Ceres' cost),
without robust kernels. `termination`: CONVERGENCE, NO_CONVERGENCE, FAILURE or a solver's own;
`converged` is whether the convergence test fired.)doc")
      .def_readonly("vertices", &SolveSummary::vertices)
      .def_readonly("factors", &SolveSummary::factors)
      .def_readonly("components", &SolveSummary::components)
      .def_readonly("initial_chi2", &SolveSummary::initial_chi2)
      .def_readonly("final_chi2", &SolveSummary::final_chi2)
      .def_readonly("iterations", &SolveSummary::iterations)
      .def_readonly("solve_seconds", &SolveSummary::solve_seconds)
      .def_readonly("total_seconds", &SolveSummary::total_seconds)
      .def_readonly("termination", &SolveSummary::termination)
      .def_readonly("converged", &SolveSummary::converged);

  py::class_<IterationRecord>(m, "IterationRecord", "One minimizer iteration (0: the start).")
      .def_readonly("iteration", &IterationRecord::iteration)
      .def_readonly("chi2", &IterationRecord::chi2, "objective after it (robust if kernels)")
      .def_readonly("seconds", &IterationRecord::seconds, "since the solve started")
      .def_readonly("step_accepted", &IterationRecord::step_accepted);

  py::class_<PriorAlignmentReport>(m, "PriorAlignmentReport",
                                   "How a composed guess was moved onto the priors, per "
                                   "component: rigidly, onto one pose prior, or translated.")
      .def_readonly("rigid", &PriorAlignmentReport::rigid)
      .def_readonly("pose", &PriorAlignmentReport::pose)
      .def_readonly("translated", &PriorAlignmentReport::translated);

  py::class_<InitialGuessReport>(m, "InitialGuessReport", "Where a solve started.")
      .def_property_readonly(
          "used", [](const InitialGuessReport& self) { return InitialGuessName(self.used); },
          "the guess used (what 'auto' chose)")
      .def_readonly("estimates_chi2", &InitialGuessReport::estimates_chi2)
      .def_readonly("guess_chi2", &InitialGuessReport::guess_chi2)
      .def_readonly("fallback_reason", &InitialGuessReport::fallback_reason)
      .def_readonly("aligned", &InitialGuessReport::aligned)
      .def_readonly("alignment", &InitialGuessReport::alignment)
      .def_readonly("seconds", &InitialGuessReport::seconds);

  py::class_<OptimizerSummary, SolveSummary>(m, "OptimizerSummary", "What optimize() did.")
      .def_readonly("constant_vertices", &OptimizerSummary::constant_vertices,
                    "held constant: one gauge vertex per component without priors, and the "
                    "fixed ones")
      .def_readonly("rotation_constant_vertices", &OptimizerSummary::rotation_constant_vertices)
      .def_readonly("initial_objective", &OptimizerSummary::initial_objective,
                    "sum of rho(chi2) over factors (= chi2 without kernels)")
      .def_readonly("final_objective", &OptimizerSummary::final_objective)
      .def_readonly("initial_guess", &OptimizerSummary::initial_guess)
      .def_readonly("ordering", &OptimizerSummary::ordering)
      .def_readonly("minimizer", &OptimizerSummary::minimizer)
      .def_readonly("ordering_seconds", &OptimizerSummary::ordering_seconds)
      .def_readonly("build_seconds", &OptimizerSummary::build_seconds)
      .def_readonly("preprocessor_seconds", &OptimizerSummary::preprocessor_seconds)
      .def_readonly("minimizer_seconds", &OptimizerSummary::minimizer_seconds)
      .def_readonly("linear_solver_seconds", &OptimizerSummary::linear_solver_seconds)
      .def_readonly("linear_solves", &OptimizerSummary::linear_solves)
      .def_readonly("ceres_report", &OptimizerSummary::ceres_report)
      .def_readonly("trace", &OptimizerSummary::trace)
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
  options.def_readwrite("inlier_probability", &GncOptions::inlier_probability)
      .def_readwrite("mu_factor", &GncOptions::mu_factor)
      .def_readwrite("max_steps", &GncOptions::max_steps)
      .def_readwrite("weight_tolerance", &GncOptions::weight_tolerance)
      .def_readwrite("iterations_per_step", &GncOptions::iterations_per_step)
      .def_readwrite("refine_kept", &GncOptions::refine_kept);
  DefEnumProperty(options, "loss", &GncOptions::loss, &ParseGncLoss, &GncLossName,
                  "tls (truncated least squares) or gm (Geman-McClure)");
  DefEnumProperty(
      options, "start", &GncOptions::start,
      {{GncOptions::Start::kOdometry, "odometry"}, {GncOptions::Start::kEstimates, "estimates"}},
      "odometry (composed along the trusted factors) or estimates");

  py::class_<GncSummary, SolveSummary>(m, "GncSummary", "What optimize_gnc() did.")
      .def_readonly("weights", &GncSummary::weights, "per factor, its final weight")
      .def_readonly("rejected", &GncSummary::rejected, "factor indices of rejected closures")
      .def_readonly("kept", &GncSummary::kept, "factor indices of kept closures")
      .def_readonly("steps", &GncSummary::steps)
      .def_readonly("final_mu", &GncSummary::final_mu)
      .def_readonly("kept_chi2", &GncSummary::kept_chi2);

  DefSolver(m, "optimize_gnc", &OptimizeGnc, "GncOptions()",
            "Optimizes in place with graduated non-convexity over the loop closures; odometry and "
            "priors are trusted. Returns a GncSummary naming the rejected closures.");
}

void BindConsistentOptimization(py::module_& m) {
  py::class_<ConsistencyOptions> check =
      OptionsClass<ConsistencyOptions>(m, "ConsistencyOptions", R"doc(
The loop closures' pairwise consistency (loop_closure_consistency.h). Keyword arguments set
fields.)doc");
  check.def_readwrite("inlier_probability", &ConsistencyOptions::inlier_probability)
      .def_readwrite("window", &ConsistencyOptions::window,
                     "closures compared when their ends lie within this many odometry steps")
      .def_readwrite("max_neighbours", &ConsistencyOptions::max_neighbours)
      .def_readwrite("min_support", &ConsistencyOptions::min_support);
  py::class_<ConsistentOptimizationOptions> options =
      OptionsClass<ConsistentOptimizationOptions>(m, "ConsistentOptimizationOptions", R"doc(
The solve that keeps the consistent loop closures (consistent_optimization.h). Keyword
arguments set fields.)doc");
  options.def_readwrite("consistency", &ConsistentOptimizationOptions::consistency)
      .def_readwrite("pairwise_only", &ConsistentOptimizationOptions::pairwise_only,
                     "keep the loop closures the pairwise check finds supported and solve once "
                     "(no map tests)")
      .def_readwrite("solve", &ConsistentOptimizationOptions::solve,
                     "every solve's OptimizerOptions (the first starts from its initial_guess)")
      .def_readwrite("admit_probability", &ConsistentOptimizationOptions::admit_probability)
      .def_readwrite("map_probability", &ConsistentOptimizationOptions::map_probability)
      .def_readwrite("max_map_checks", &ConsistentOptimizationOptions::max_map_checks)
      .def_readwrite("max_cluster_check", &ConsistentOptimizationOptions::max_cluster_check)
      .def_readwrite("max_cluster_passes", &ConsistentOptimizationOptions::max_cluster_passes)
      .def_readwrite("max_rounds", &ConsistentOptimizationOptions::max_rounds);

  py::class_<ConsistencyReport>(m, "ConsistencyReport", "What the pairwise check found.")
      .def_readonly("supported", &ConsistencyReport::supported)
      .def_readonly("unsupported", &ConsistencyReport::unsupported)
      .def_readonly("rejected", &ConsistencyReport::rejected)
      .def_readonly("unchecked", &ConsistencyReport::unchecked)
      .def_readonly("clusters", &ConsistencyReport::clusters)
      .def_readonly("pairs", &ConsistencyReport::pairs)
      .def_readonly("inconsistent_pairs", &ConsistencyReport::inconsistent_pairs);
  py::class_<ConsistentOptimizationSummary, SolveSummary>(m, "ConsistentOptimizationSummary",
                                                          "What optimize_consistent() did.")
      .def_readonly("consistency", &ConsistentOptimizationSummary::consistency)
      .def_readonly("kept", &ConsistentOptimizationSummary::kept, "factor indices of kept closures")
      .def_readonly("rejected", &ConsistentOptimizationSummary::rejected,
                    "factor indices of rejected closures")
      .def_readonly("rounds", &ConsistentOptimizationSummary::rounds)
      .def_readonly("kept_chi2", &ConsistentOptimizationSummary::kept_chi2);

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
  options.def_readwrite("line_search", &CycleOptions::line_search)
      .def_readwrite("max_iterations", &CycleOptions::max_iterations)
      .def_readwrite("max_inner_iterations", &CycleOptions::max_inner_iterations)
      .def_readwrite("constraint_tolerance", &CycleOptions::constraint_tolerance)
      .def_readwrite("function_tolerance", &CycleOptions::function_tolerance)
      .def_readwrite("stall_tolerance", &CycleOptions::stall_tolerance)
      .def_readwrite("max_reduced_products", &CycleOptions::max_reduced_products)
      .def_readwrite("max_reduced_nonzeros", &CycleOptions::max_reduced_nonzeros)
      .def_readwrite("path_equations", &CycleOptions::path_equations,
                     "list of PathEquation (assign a whole list: the getter returns a copy)");
  DefEnumProperty(options, "method", &CycleOptions::method, &ParseCycleMethod, &CycleMethodName,
                  "lagrange or augmented_lagrangian");
  DefEnumProperty(options, "basis", &CycleOptions::basis, &ParseCycleBasisKind, &CycleBasisKindName,
                  "the loops enforced (cycle_basis.h names)");
  DefEnumProperty(options, "start", &CycleOptions::start,
                  {{CycleOptions::Start::kMeasurements, "measurements"},
                   {CycleOptions::Start::kEstimates, "estimates"}},
                  "edge relative poses start at the measurements or at the estimates");

  py::class_<CycleSolverSummary, SolveSummary>(m, "CycleSolverSummary",
                                               "What optimize_cycle_space() did.")
      .def_readonly("edges", &CycleSolverSummary::edges)
      .def_readonly("loops", &CycleSolverSummary::loops)
      .def_readonly("path_equations", &CycleSolverSummary::path_equations)
      .def_readonly("loop_steps", &CycleSolverSummary::loop_steps)
      .def_readonly("reduced_nonzeros", &CycleSolverSummary::reduced_nonzeros)
      .def_readonly("inner_iterations", &CycleSolverSummary::inner_iterations)
      .def_readonly("line_search_steps", &CycleSolverSummary::line_search_steps)
      .def_readonly("second_order_corrections", &CycleSolverSummary::second_order_corrections)
      .def_readonly("merit_evaluations", &CycleSolverSummary::merit_evaluations)
      .def_readonly("line_search_seconds", &CycleSolverSummary::line_search_seconds)
      .def_readonly("edge_chi2", &CycleSolverSummary::edge_chi2)
      .def_readonly("max_loop_residual", &CycleSolverSummary::max_loop_residual)
      .def_readonly("basis_seconds", &CycleSolverSummary::basis_seconds);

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
