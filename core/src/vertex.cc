#include "cairn/core/vertex.h"

namespace cairn {

int AmbientSize(VertexKind kind) { return kind == VertexKind::kSE2 ? 3 : 7; }
int TangentSize(VertexKind kind) { return kind == VertexKind::kSE2 ? 3 : 6; }
const char* VertexKindName(VertexKind kind) { return kind == VertexKind::kSE2 ? "SE2" : "SE3"; }

}  // namespace cairn
