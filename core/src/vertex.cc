#include "cairn/core/vertex.h"

namespace cairn {

int AmbientSize(VertexKind kind) { return kind == VertexKind::kSE2 ? 3 : 7; }
int TangentSize(VertexKind kind) { return kind == VertexKind::kSE2 ? 3 : 6; }
const char* VertexKindName(VertexKind kind) { return kind == VertexKind::kSE2 ? "SE2" : "SE3"; }
const char* VertexKindTag(VertexKind kind) {
  return kind == VertexKind::kSE2 ? kVertexSE2Tag : kVertexSE3Tag;
}

bool PoseKindOfTag(std::string_view tag, VertexKind* kind) {
  if (tag == kVertexSE2Tag) {
    *kind = VertexKind::kSE2;
  } else if (tag == kVertexSE3Tag) {
    *kind = VertexKind::kSE3;
  } else {
    return false;
  }
  return true;
}

bool IsPoseOfKind(const Vertex& vertex, VertexKind kind) {
  return vertex.tag == VertexKindTag(kind);
}

Status PoseKindOf(const Vertex& vertex, std::string_view who, VertexKind* kind) {
  if (PoseKindOfTag(vertex.tag, kind)) return Status::Ok();
  return Status::FailedPrecondition(std::string(who) + " needs pose vertices (" + kVertexSE2Tag +
                                    ", " + kVertexSE3Tag + "), vertex " +
                                    std::to_string(vertex.id) + " is " + vertex.tag);
}

}  // namespace cairn
