// cairn.OnlineClosureGate: loop closures judged on arrival against an IncrementalOptimizer.
#include <exception>
#include <functional>
#include <memory>
#include <string>
#include <utility>

#include <pybind11/functional.h>
#include <pybind11/stl.h>

#include "bindings.h"
#include "cairn/solvers/online_closure_gate.h"
#include "enum_property.h"
#include "errors.h"
#include "fields.h"
#include "incremental_handle.h"

namespace cairn {
namespace python {

namespace py = pybind11;

namespace {

// The gate and the optimizer it judges against (a Python object kept alive with it).
struct GateHandle {
  GateHandle(py::object optimizer_object, const ClosureGateOptions& options)
      : optimizer(std::move(optimizer_object)),
        gate(optimizer.cast<IncrementalHandle&>().optimizer.get(), options) {}

  py::object optimizer;
  OnlineClosureGate gate;
};

void BindOptionsAndRecords(py::module_& m) {
  py::class_<ClosureGateOptions> options = OptionsClass<ClosureGateOptions>(
      m, "ClosureGateOptions", "Options of OnlineClosureGate. Keyword arguments set fields.");
  options
      .def_readwrite("accept_probability", &ClosureGateOptions::accept_probability,
                     "the gate's chi-square quantile, in (0, 1)")
      .def_readwrite("reject_scale", &ClosureGateOptions::reject_scale,
                     "rejected beyond this multiple of the quantile (deferred below)")
      .def_readwrite("max_leverage", &ClosureGateOptions::max_leverage,
                     "a closure that fits is accepted alone up to this leverage")
      .def_readwrite("support_window", &ClosureGateOptions::support_window,
                     "closures support each other when their ends lie within this many ids")
      .def_readwrite("max_rechecks", &ClosureGateOptions::max_rechecks,
                     "a deferred closure is rejected after this many failed re-judgements")
      .def_readwrite("max_deferred", &ClosureGateOptions::max_deferred,
                     "the most closures kept deferred (the oldest is rejected)")
      .def_readwrite("use_unit_variance", &ClosureGateOptions::use_unit_variance,
                     "judge with the map's a-posteriori covariance (variance of unit weight)");
  DefValidate(options, "Raises InvalidArgumentError for a field out of range.");

  py::class_<OfferedClosure>(m, "OfferedClosure", "A closure offered to the gate and its verdict.")
      .def_readonly("factor", &OfferedClosure::factor)
      .def_property_readonly(
          "verdict",
          [](const OfferedClosure& self) { return std::string(ClosureVerdictName(self.verdict)); },
          "pending, accepted, deferred, rejected or retracted")
      .def_readonly("distance", &OfferedClosure::distance, "at its last judgement")
      .def_readonly("leverage", &OfferedClosure::leverage, "at its last judgement")
      .def_readonly("threshold", &OfferedClosure::threshold, "the chi-square quantile")
      .def_readonly("judgements", &OfferedClosure::judgements)
      .def_readonly("supported", &OfferedClosure::supported, "accepted with a supporting closure")
      .def_readonly("revived", &OfferedClosure::revived, "accepted after it was deferred")
      .def_readonly("key", &OfferedClosure::key, "the optimizer's key once accepted, else -1");

  py::class_<ClosureGateSummary> summary(m, "ClosureGateSummary",
                                         "What one update() of the gate did.");
  CAIRN_PY_READONLY(summary, judged, pairs, accepted, supported, revived, rejected, unit_variance,
                    optimizer_updates, last_update, gate_seconds, seconds);
  summary.def_readonly("deferred", &ClosureGateSummary::deferred, "deferred after this update")
      .def_readonly("iterations", &ClosureGateSummary::iterations, "over its optimizer updates")
      .def_readonly("converged", &ClosureGateSummary::converged, "every one of them");
}

}  // namespace

void BindClosureGate(py::module_& m) {
  BindOptionsAndRecords(m);
  py::class_<GateHandle>(m, "OnlineClosureGate", R"doc(
Loop closures judged on arrival against an IncrementalOptimizer's map: add what you trust
(vertices, odometry, priors) to the optimizer, offer loop closures here, and call the gate's
update() instead of the optimizer's. A closure is accepted (added to the optimizer) when it fits
the map and the map knows its relative pose well enough to check it, or when a nearby closure
supports it; rejected when far from the map; deferred otherwise, and judged again when accepted
closures move the map. Not thread-safe.)doc")
      .def(py::init([](py::object optimizer, const ClosureGateOptions& options) {
             if (!py::isinstance<IncrementalHandle>(optimizer))
               throw py::type_error("OnlineClosureGate needs an IncrementalOptimizer");
             return std::make_unique<GateHandle>(std::move(optimizer), options);
           }),
           py::arg("optimizer"), py::arg_v("options", ClosureGateOptions(), "ClosureGateOptions()"))
      .def(
          "offer",
          [](GateHandle& self, Factor closure) {
            int64_t ticket = 0;
            ThrowIfError(self.gate.Offer(std::move(closure), &ticket));
            return ticket;
          },
          py::arg("closure"),
          "Offers a loop closure (checked now, as add_factor would); returns its index in "
          "closures.")
      .def(
          "update",
          [](GateHandle& self, int max_iterations, double max_seconds,
             const std::function<py::object(const IncrementalIteration&)>& callback) {
            std::exception_ptr raised;
            const UpdateBudget budget =
                PythonBudget(max_iterations, max_seconds, callback, &raised);
            ClosureGateSummary summary;
            const Status status = self.gate.Update(budget, &summary);
            if (raised) std::rethrow_exception(raised);
            ThrowIfError(status);
            return summary;
          },
          py::arg("max_iterations") = UpdateBudget().max_iterations, py::arg("max_seconds") = 0.0,
          py::arg("callback") = py::none(),
          "Updates the map, judges the offered and deferred closures, updates again with those "
          "accepted (the budget applies to each of the optimizer's updates).")
      .def(
          "retract",
          [](GateHandle& self, int64_t ticket) { ThrowIfError(self.gate.Retract(ticket)); },
          py::arg("ticket"),
          "Removes an accepted closure from the optimizer (update after); its verdict becomes "
          "retracted.")
      .def(
          "closure",
          [](const GateHandle& self, int64_t ticket) {
            if (ticket < 0 || ticket >= static_cast<int64_t>(self.gate.closures().size()))
              throw py::index_error("no closure with ticket " + std::to_string(ticket));
            return self.gate.closures()[ticket];
          },
          py::arg("ticket"), "The closure offer() returned `ticket` for, with its verdict.")
      .def_property_readonly(
          "closures", [](const GateHandle& self) { return self.gate.closures(); },
          "every closure offered, in the order offered (a copy: closure(ticket) reads one)");
}

}  // namespace python
}  // namespace cairn
