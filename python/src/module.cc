// The extension module cairn._cairn; python/cairn/__init__.py re-exports it as `cairn`.
#include <pybind11/pybind11.h>

#include "bindings.h"
#include "cairn/version.h"
#include "errors.h"
#include "registry.h"

PYBIND11_MODULE(_cairn, module) {
  module.doc() =
      "cairn: pose-graph SLAM back-end on Ceres Solver (build graphs, optimize, covariances, "
      "incremental and hierarchical solving, graph analysis, simulation, evaluation).";
  module.attr("__version__") = cairn::VersionString();  // the library loaded
  cairn::python::RegisterErrors(module);
  cairn::python::BindRegistry(module);
  cairn::python::BindGraph(module);
  cairn::python::BindIo(module);
  cairn::python::BindOptimize(module);
  cairn::python::BindCovariance(module);
  cairn::python::BindIncremental(module);
  cairn::python::BindClosureGate(module);
  cairn::python::BindHierarchy(module);
  cairn::python::BindAnalysis(module);
  cairn::python::BindSimulation(module);
  cairn::python::BindEvaluation(module);
}
