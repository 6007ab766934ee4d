// The extension module cairn._cairn; python/cairn/__init__.py re-exports it as `cairn`.
#include <pybind11/pybind11.h>

#include "bindings.h"
#include "cairn/version.h"
#include "errors.h"
#include "registry.h"

namespace cairn {
namespace python {
namespace {

// Every binder: the errors (errors.h) and registries (registry.h) first, then those of
// bindings.h in its order (later ones use earlier classes in their signatures).
void BindAll(pybind11::module_& module) {
  for (void (*bind)(pybind11::module_&) :
       {RegisterErrors, BindRegistry, BindGraph, BindIo, BindOptimize, BindCovariance,
        BindIncremental, BindClosureGate, BindHierarchy, BindAnalysis, BindSimulation,
        BindEvaluation}) {
    bind(module);
  }
}

}  // namespace
}  // namespace python
}  // namespace cairn

PYBIND11_MODULE(_cairn, module) {
  module.doc() =
      "cairn: pose-graph SLAM back-end on Ceres Solver (build graphs, optimize, covariances, "
      "incremental and hierarchical solving, graph analysis, simulation, evaluation).";
  module.attr("__version__") = cairn::VersionString();  // the library loaded
  cairn::python::BindAll(module);
}
