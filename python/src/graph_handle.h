#ifndef CAIRN_PYTHON_GRAPH_HANDLE_H_
#define CAIRN_PYTHON_GRAPH_HANDLE_H_

#include <utility>

#include "cairn/core/pose_graph.h"
#include "registry.h"

namespace cairn {
namespace python {

// What cairn.PoseGraph wraps: a PoseGraph and the registry it points to, kept alive together.
// Copies share the registry.
struct GraphHandle {
  explicit GraphHandle(RegistryPtr graph_registry)
      : registry(std::move(graph_registry)), graph(registry.get()) {}

  RegistryPtr registry;
  PoseGraph graph;
};

}  // namespace python
}  // namespace cairn

#endif  // CAIRN_PYTHON_GRAPH_HANDLE_H_
