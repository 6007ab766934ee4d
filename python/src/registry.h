#ifndef CAIRN_PYTHON_REGISTRY_H_
#define CAIRN_PYTHON_REGISTRY_H_

#include <memory>

#include <pybind11/pybind11.h>

#include "cairn/core/factor_registry.h"

namespace cairn {
namespace python {

// Registries are shared: every graph, incremental optimizer and hierarchy made on one holds it,
// so it lives as long as they do (PoseGraph keeps a plain pointer to it).
using RegistryPtr = std::shared_ptr<FactorRegistry>;

// A new registry holding the built-in variable and factor types.
RegistryPtr NewBuiltinRegistry();
// The registry used when none is given: the built-ins, plus the plugins cairn.load_plugin
// loaded into it. Adding types never invalidates a graph's view (the registry's maps keep their
// entries in place); every binding holds the GIL, so no lookup runs while a plugin is added.
const RegistryPtr& DefaultRegistry();
// `registry`, or the default one when it is null (None from Python).
RegistryPtr RegistryOrDefault(RegistryPtr registry);

// cairn.Registry, cairn.default_registry, cairn.load_plugin.
void BindRegistry(pybind11::module_& module);

}  // namespace python
}  // namespace cairn

#endif  // CAIRN_PYTHON_REGISTRY_H_
