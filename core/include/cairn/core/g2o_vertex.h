#ifndef CAIRN_CORE_G2O_VERTEX_H_
#define CAIRN_CORE_G2O_VERTEX_H_

#include <string>
#include <string_view>
#include <vector>

#include "cairn/core/status.h"
#include "cairn/core/variable_type.h"
#include "cairn/core/vertex.h"

namespace cairn {

// "name:line: tag", the location prefix of every message about a file's line.
std::string Location(const std::string& name, int line, std::string_view tag);

// Parses the fields after a g2o vertex line's tag ("id values...") as a vertex of `type` (the
// registry's variable type of that tag: FactorRegistry::FindVariable): id, tag and estimate
// through the type's parse or the default layout. The estimate is not normalized yet
// (PoseGraph::AddVertex does that).
Status ParseG2oVertex(const VariableType& type, const std::vector<std::string_view>& fields,
                      Vertex* vertex);

}  // namespace cairn

#endif  // CAIRN_CORE_G2O_VERTEX_H_
