#include "registry.h"

#include <string>
#include <vector>

#include <pybind11/stl.h>

#include "cairn/core/factor_plugin.h"
#include "cairn/factors/builtin_factors.h"
#include "errors.h"

namespace cairn {
namespace python {

namespace py = pybind11;

RegistryPtr NewBuiltinRegistry() {
  auto registry = std::make_shared<FactorRegistry>();
  ThrowIfError(RegisterBuiltinFactors(registry.get()));
  return registry;
}

const RegistryPtr& DefaultRegistry() {
  static const RegistryPtr registry = NewBuiltinRegistry();
  return registry;
}

RegistryPtr RegistryOrDefault(RegistryPtr registry) {
  return registry != nullptr ? std::move(registry) : DefaultRegistry();
}

namespace {

std::vector<std::string> LoadPlugin(const std::string& path, RegistryPtr registry) {
  std::vector<std::string> tags;
  ThrowIfError(LoadFactorPlugin(path, RegistryOrDefault(std::move(registry)).get(), &tags));
  return tags;
}

}  // namespace

void BindRegistry(py::module_& m) {
  py::class_<FactorRegistry, RegistryPtr>(m, "Registry", R"doc(
The variable types (vertex tags) and factor types (edge tags) a graph accepts.

Registry() holds cairn's built-in types; load_plugin adds a C++ plugin's. Graphs, incremental
optimizers and hierarchies made without a registry use default_registry().)doc")
      .def(py::init(&NewBuiltinRegistry), "A registry holding the built-in types.")
      .def("factor_tags", &FactorRegistry::Tags, "The factor tags, sorted.")
      .def("variable_tags", &FactorRegistry::VariableTags, "The variable (vertex) tags, sorted.")
      .def(
          "load_plugin",
          [](const RegistryPtr& self, const std::string& path) { return LoadPlugin(path, self); },
          py::arg("path"),
          "Loads a factor plugin (a shared library built against this cairn, see "
          "cairn/core/factor_plugin.h) and registers its types here; returns its tags. A path "
          "without '/' is relative to the working directory.");
  m.def("default_registry", &DefaultRegistry,
        "The registry used when none is given: the built-ins and every plugin load_plugin "
        "loaded into it.");
  m.def("load_plugin", &LoadPlugin, py::arg("path"), py::arg("registry") = py::none(),
        "Loads a factor plugin into `registry` (default: default_registry()) and returns the "
        "tags it registered. Raises cairn.Error naming the file when it cannot be loaded.");
}

}  // namespace python
}  // namespace cairn
