// The Python side's IncrementalOptimizer: the optimizer and the registry it points to.
#ifndef CAIRN_PYTHON_INCREMENTAL_HANDLE_H_
#define CAIRN_PYTHON_INCREMENTAL_HANDLE_H_

#include <exception>
#include <functional>
#include <memory>
#include <string>
#include <unordered_map>
#include <utility>
#include <vector>

#include <pybind11/pybind11.h>

#include "cairn/solvers/incremental_optimizer.h"
#include "errors.h"
#include "registry.h"

namespace cairn {
namespace python {

// The optimizer and the registry it points to, kept alive together.
struct IncrementalHandle {
  IncrementalHandle(RegistryPtr optimizer_registry, const IncrementalOptions& options)
      : registry(std::move(optimizer_registry)),
        optimizer(std::make_unique<IncrementalOptimizer>(registry.get(), options)) {}

  // Adds a vertex, remembering its estimate's size for estimate().
  void AddVertex(VertexId id, const std::string& tag, const std::vector<double>& estimate,
                 bool fixed) {
    ThrowIfError(optimizer->AddVertex(id, tag, estimate.data(), fixed));
    ambient_size_of[id] = static_cast<int>(estimate.size());
  }

  RegistryPtr registry;
  std::unique_ptr<IncrementalOptimizer> optimizer;
  std::unordered_map<VertexId, int> ambient_size_of;  // of every vertex added and not removed
};

// An UpdateBudget from update()'s arguments; `raised` receives an exception the Python
// callback raised (it stops the update; the caller rethrows it after).
UpdateBudget PythonBudget(
    int max_iterations, double max_seconds,
    const std::function<pybind11::object(const IncrementalIteration&)>& callback,
    std::exception_ptr* raised);

}  // namespace python
}  // namespace cairn

#endif  // CAIRN_PYTHON_INCREMENTAL_HANDLE_H_
