#ifndef CAIRN_PYTHON_BINDINGS_H_
#define CAIRN_PYTHON_BINDINGS_H_

#include <pybind11/pybind11.h>

namespace cairn {
namespace python {

// One function per file bind_<name>.cc, called in this order by module.cc (later ones use the
// classes of earlier ones in their signatures).
void BindGraph(pybind11::module_& module);
void BindIo(pybind11::module_& module);
void BindOptimize(pybind11::module_& module);
void BindCovariance(pybind11::module_& module);
void BindIncremental(pybind11::module_& module);
void BindClosureGate(pybind11::module_& module);
void BindHierarchy(pybind11::module_& module);
void BindAnalysis(pybind11::module_& module);
void BindSimulation(pybind11::module_& module);
void BindEvaluation(pybind11::module_& module);

}  // namespace python
}  // namespace cairn

#endif  // CAIRN_PYTHON_BINDINGS_H_
