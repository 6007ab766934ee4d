#ifndef CAIRN_CORE_G2O_VERTEX_H_
#define CAIRN_CORE_G2O_VERTEX_H_

#include <string>
#include <string_view>
#include <vector>

#include "cairn/core/status.h"
#include "cairn/core/vertex.h"

namespace cairn {

// "name:line: tag", the location prefix of every message about a file's line.
std::string Location(const std::string& name, int line, std::string_view tag);

// g2o vertex lines (VERTEX_SE2, VERTEX_SE3:QUAT); false when `tag` is not a vertex tag.
bool IsG2oVertexTag(std::string_view tag);
// Parses the fields after a vertex tag into `vertex` (id, kind, estimate; not normalized).
Status ParseG2oVertex(std::string_view tag, const std::vector<std::string_view>& fields,
                      Vertex* vertex);

}  // namespace cairn

#endif  // CAIRN_CORE_G2O_VERTEX_H_
