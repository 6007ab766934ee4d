// cairn.IncrementalOptimizer and its options and summaries.
#include <array>
#include <exception>
#include <memory>
#include <string>
#include <unordered_map>
#include <utility>
#include <vector>

#include <pybind11/eigen.h>
#include <pybind11/functional.h>
#include <pybind11/stl.h>

#include "bindings.h"
#include "cairn/solvers/incremental_optimizer.h"
#include "enum_property.h"
#include "errors.h"
#include "fields.h"
#include "graph_handle.h"
#include "incremental_handle.h"
#include "numpy_io.h"

namespace cairn {
namespace python {

namespace py = pybind11;

namespace {

int64_t AddFactorTo(IncrementalHandle& self, Factor factor) {
  int64_t key = 0;
  ThrowIfError(self.optimizer->AddFactor(std::move(factor), &key));
  return key;
}

// The joint marginal covariance of `ids` (one: its marginal).
Eigen::MatrixXd CovarianceOf(const IncrementalHandle& self, const std::vector<VertexId>& ids) {
  Eigen::MatrixXd covariance;
  ThrowIfError(self.optimizer->MarginalCovariance(ids, &covariance));
  return covariance;
}

// Whether update() goes on after its callback returned `result`: None or true yes, false no
// (Python's or numpy's booleans; no other value converts).
bool ContinueAfter(const py::object& result) {
  if (result.is_none()) return true;
  py::detail::make_caster<bool> boolean;
  if (!boolean.load(result, /*convert=*/false)) {
    throw py::type_error("update's callback must return None, True or False, not " +
                         std::string(py::str(py::type::of(result).attr("__name__"))));
  }
  return py::detail::cast_op<bool>(boolean);
}

}  // namespace

UpdateBudget PythonBudget(int max_iterations, double max_seconds,
                          const std::function<py::object(const IncrementalIteration&)>& callback,
                          std::exception_ptr* raised) {
  UpdateBudget budget;
  budget.max_iterations = max_iterations;
  budget.max_seconds = max_seconds;
  // An exception in the callback stops the Update and is raised after it.
  if (callback) {
    budget.callback = [callback, raised](const IncrementalIteration& iteration) {
      if (*raised) return false;  // raised already: stop without calling it again
      try {
        return ContinueAfter(callback(iteration));
      } catch (...) {
        *raised = std::current_exception();
        return false;
      }
    };
  }
  return budget;
}

namespace {

void BindOptionsAndSummaries(py::module_& m) {
  py::class_<IncrementalOptions> options =
      OptionsClass<IncrementalOptions>(m, "IncrementalOptions", R"doc(
Options of IncrementalOptimizer. Keyword arguments set fields.)doc");
  options
      .def_readwrite("relinearize_threshold", &IncrementalOptions::relinearize_threshold,
                     "a variable is relinearized when its step's largest tangent coordinate "
                     "exceeds this (metres / radians)")
      .def_readwrite("refactorize_fraction", &IncrementalOptions::refactorize_fraction,
                     "refactorize whole in a fresh order when re-eliminating the rows a "
                     "relinearization changes would cost more than this fraction of the whole")
      .def_readwrite("refresh_fill_ratio", &IncrementalOptions::refresh_fill_ratio,
                     "new elimination order when the factor's fill grows past this ratio")
      .def_readwrite("shorten_runaway_steps", &IncrementalOptions::shorten_runaway_steps,
                     "halve a step that more than doubles its factors' objective; False: plain "
                     "Gauss-Newton");
  DefValidate(options, "Raises InvalidArgumentError for a field out of range.");

  py::class_<IncrementalIteration> iteration(
      m, "IncrementalIteration", "One Gauss-Newton iteration of update(), for its callback.");
  CAIRN_PY_READONLY(iteration, iteration, max_step, relinearized_variables, seconds);

  py::class_<UpdateSummary> summary(m, "UpdateSummary", "What one update() did.");
  CAIRN_PY_READONLY(summary, iterations, relinearized_variables, relinearized_factors, refactorized,
                    max_step, seconds);
  summary
      .def_property_readonly(
          "termination",
          [](const UpdateSummary& self) { return std::string(TerminationName(self.termination)); },
          "CONVERGENCE, ITERATION_LIMIT, TIME_LIMIT, USER_STOP or NO_DECREASE (the step ran "
          "away even shortened)")
      .def_property_readonly("converged", &UpdateSummary::converged)
      .def_readonly(
          "shortened_steps", &UpdateSummary::shortened_steps,
          "steps halved because they ran away (more than doubled their factors' objective)")
      .def_readonly("reeliminations", &UpdateSummary::reeliminations,
                    "relinearizations done by re-eliminating the rows they change in place");
}

}  // namespace

void BindIncremental(py::module_& m) {
  BindOptionsAndSummaries(m);
  py::class_<IncrementalHandle>(m, "IncrementalOptimizer", R"doc(
The exact incremental counterpart of optimize() (iSAM-style, on CHOLMOD's sparse updates): add
vertices and factors between calls to update(), which starts from the last estimate and changes
only what the new data touches. Gauss-Newton, its step halved where it would run away (on
wrong data): give new poses a good initial guess (the odometry's prediction). Not thread-safe.)doc")
      .def(py::init([](RegistryPtr registry, const IncrementalOptions& options) {
             return std::make_unique<IncrementalHandle>(RegistryOrDefault(std::move(registry)),
                                                        options);
           }),
           py::arg("registry") = py::none(),
           py::arg_v("options", IncrementalOptions(), "IncrementalOptions()"),
           "An empty optimizer over `registry` (default: default_registry()).")
      .def(
          "add_pose",
          [](IncrementalHandle& self, VertexId id, const py::handle& pose, bool fixed) {
            std::vector<double> estimate = FlatValues(pose, "pose");
            const VertexKind kind = PoseKindOfSize(estimate.size(), "pose");
            self.AddVertex(id, VertexKindTag(kind), estimate, fixed);
          },
          py::arg("id"), py::arg("pose"), py::arg("fixed") = false,
          "Adds a pose (3 values SE2, 7 SE3) with its initial estimate.")
      .def(
          "add_vertex",
          [](IncrementalHandle& self, VertexId id, const std::string& tag,
             const py::handle& estimate, bool fixed) {
            std::vector<double> values = EstimateOfType(*self.registry, tag, estimate);
            self.AddVertex(id, tag, values, fixed);
          },
          py::arg("id"), py::arg("tag"), py::arg("estimate"), py::arg("fixed") = false,
          "Adds a vertex of any registered variable type with its initial estimate.")
      .def("add_factor", &AddFactorTo, py::arg("factor"),
           "Adds a factor between vertices already added; returns its key for remove_factor.")
      .def(
          "add_relative_pose",
          [](IncrementalHandle& self, VertexId i, VertexId j, const py::handle& measurement,
             const Eigen::MatrixXd& information) {
            return AddFactorTo(
                self,
                RelativePoseFactor(i, j, FlatValues(measurement, "measurement"), information));
          },
          py::arg("i"), py::arg("j"), py::arg("measurement"), py::arg("information"),
          "Adds EDGE_SE2 / EDGE_SE3:QUAT (X_i^-1 X_j); returns its key.")
      .def(
          "add_pose_prior",
          [](IncrementalHandle& self, VertexId i, const py::handle& pose,
             const Eigen::MatrixXd& information) {
            return AddFactorTo(self, PosePriorFactor(i, FlatValues(pose, "pose"), information));
          },
          py::arg("i"), py::arg("pose"), py::arg("information"),
          "Adds EDGE_PRIOR_SE2 / EDGE_SE3_PRIOR; returns its key.")
      .def(
          "add_position_prior",
          [](IncrementalHandle& self, VertexId i, const py::handle& position,
             const Eigen::MatrixXd& information) {
            return AddFactorTo(
                self, PositionPriorFactor(i, FlatValues(position, "position"), information));
          },
          py::arg("i"), py::arg("position"), py::arg("information"),
          "Adds EDGE_PRIOR_SE2_XY / EDGE_SE3_XYZ_PRIOR (2 or 3 values); returns its key.")
      .def(
          "remove_factor",
          [](IncrementalHandle& self, int64_t key) {
            ThrowIfError(self.optimizer->RemoveFactor(key));
          },
          py::arg("key"), "Removes a factor by the key its add returned (e.g. a retracted loop).")
      .def(
          "remove_vertex",
          [](IncrementalHandle& self, VertexId id) {
            ThrowIfError(self.optimizer->RemoveVertex(id));
            self.ambient_size_of.erase(id);
          },
          py::arg("id"), "Removes a vertex no factor uses.")
      .def(
          "update",
          [](IncrementalHandle& self, int max_iterations, double max_seconds,
             const std::function<py::object(const IncrementalIteration&)>& callback) {
            std::exception_ptr raised;
            const UpdateBudget budget =
                PythonBudget(max_iterations, max_seconds, callback, &raised);
            UpdateSummary summary;
            const Status status = self.optimizer->Update(budget, &summary);
            if (raised) std::rethrow_exception(raised);
            ThrowIfError(status);
            return summary;
          },
          py::arg("max_iterations") = UpdateBudget().max_iterations, py::arg("max_seconds") = 0.0,
          py::arg("callback") = py::none(), R"doc(
Brings the estimate to the optimum of everything added so far, within the budget (max_seconds 0:
none). `callback(IncrementalIteration)` runs after each iteration; returning False stops
(USER_STOP), None or True goes on, anything else raises TypeError; an exception it raises stops
the update and propagates.
Raises FailedPreconditionError when the system is singular (e.g. a pose with a position prior
alone); the data added stays: remove what made it singular and update again.)doc")
      .def(
          "estimate",
          [](const IncrementalHandle& self, VertexId id) {
            std::array<double, kMaxVertexAmbientSize> estimate{};
            ThrowIfError(self.optimizer->Estimate(id, estimate.data()));
            return NewArray(estimate.data(), self.ambient_size_of.at(id), 0);
          },
          py::arg("id"), "The current estimate of a vertex (its type's layout).")
      .def(
          "export_graph",
          [](const IncrementalHandle& self) {
            GraphHandle graph(self.registry);
            ThrowIfError(self.optimizer->ExportGraph(&graph.graph));
            return graph;
          },
          "Every vertex and factor not removed, with the current estimates, as a PoseGraph.")
      .def(
          "chi2",
          [](const IncrementalHandle& self) {
            double chi2 = 0.0;
            ThrowIfError(self.optimizer->Chi2(&chi2));
            return chi2;
          },
          "chi2 (without kernels) at the current estimate.")
      .def(
          "marginal_covariance",
          [](const IncrementalHandle& self, VertexId id) { return CovarianceOf(self, {id}); },
          py::arg("id"),
          "The marginal covariance of a vertex at the last update's linearization (poses in "
          "world-frame perturbation coordinates, metres and radians, as covariances(); other "
          "types in their manifold's tangent; zero for a fixed or gauge vertex).")
      .def("joint_marginal_covariance", &CovarianceOf, py::arg("ids"),
           "The joint marginal covariance of several distinct vertices (blocks in the order "
           "given, coordinates as marginal_covariance's).")
      .def(
          "gate_distance",
          [](const IncrementalHandle& self, const std::vector<Factor>& candidates) {
            IncrementalOptimizer::GateResult result;
            ThrowIfError(self.optimizer->GateDistance(candidates, &result));
            return py::make_tuple(result.distance, result.leverage);
          },
          py::arg("candidates"), R"doc(
(distance, leverage) of candidate factors (not added) against the current map: the chi2 they
would add with the map's uncertainty included (chi-square with their error sizes' sum as degrees
of freedom when they agree with it), and how much more uncertain the map is along them than they
are (the largest eigenvalue of J C J^T). (0, inf) when the map does not relate their vertices.)doc")
      .def(
          "variance_of_unit_weight",
          [](const IncrementalHandle& self) {
            double variance = 1.0;
            ThrowIfError(self.optimizer->VarianceOfUnitWeight(&variance));
            return variance;
          },
          "chi2 over the redundancy at the current estimate (1 without redundancy).")
      .def_property_readonly(
          "num_vertices",
          [](const IncrementalHandle& self) { return self.optimizer->vertex_count(); })
      .def_property_readonly(
          "num_factors",
          [](const IncrementalHandle& self) { return self.optimizer->factor_count(); })
      .def_property_readonly(
          "refactorizations",
          [](const IncrementalHandle& self) { return self.optimizer->refactorizations(); },
          "full factorizations so far")
      .def_property_readonly(
          "factor_nonzeros",
          [](const IncrementalHandle& self) { return self.optimizer->factor_nonzeros(); },
          "nonzeros of the current Cholesky factor");
}

}  // namespace python
}  // namespace cairn
