#ifndef CAIRN_CORE_VERTEX_H_
#define CAIRN_CORE_VERTEX_H_

#include <array>
#include <cstdint>
#include <string>

namespace cairn {

using VertexId = int64_t;

// What a vertex's parameter block holds. Layouts (ambient / tangent size):
//   kSE2: [x y theta]              3 / 3
//   kSE3: [x y z qx qy qz qw]      7 / 6
enum class VertexKind { kSE2, kSE3 };

constexpr int kMaxVertexAmbientSize = 7;

int AmbientSize(VertexKind kind);
int TangentSize(VertexKind kind);
const char* VertexKindName(VertexKind kind);  // "SE2", "SE3"

struct Vertex {
  VertexId id = 0;
  VertexKind kind = VertexKind::kSE2;
  // First AmbientSize(kind) entries are used; SE3 quaternions are kept unit-norm.
  std::array<double, kMaxVertexAmbientSize> estimate{};
  // Held constant by the optimizer (a FIX line, or set in code).
  bool fixed = false;
  // The file line this vertex came from, if any; written back verbatim while the estimate is
  // unchanged so that untouched lines round-trip byte for byte.
  std::string source_text;
};

}  // namespace cairn

#endif  // CAIRN_CORE_VERTEX_H_
