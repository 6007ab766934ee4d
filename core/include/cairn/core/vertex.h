#ifndef CAIRN_CORE_VERTEX_H_
#define CAIRN_CORE_VERTEX_H_

#include <array>
#include <cstdint>
#include <string>
#include <string_view>

#include "cairn/core/status.h"

namespace cairn {

using VertexId = int64_t;

// The most values a vertex estimate holds (VariableType::ambient_size is at most this).
constexpr int kMaxVertexAmbientSize = 7;

// One variable of the graph: a pose, a landmark, a plugin's variable. What it is (sizes,
// manifold, file line) belongs to the VariableType registered under `tag` (variable_type.h);
// the vertex itself is plain data.
struct Vertex {
  VertexId id = 0;
  std::string tag;  // file tag of its VariableType, e.g. "VERTEX_SE2", "VERTEX_XY"
  // The first ambient_size entries (of its type) are used, normalized as NormalizeEstimate
  // leaves them (e.g. unit SE3 quaternions).
  std::array<double, kMaxVertexAmbientSize> estimate{};
  // Held constant by the optimizer (a FIX line, or set in code).
  bool fixed = false;
  // The file line this vertex came from, if any; written back verbatim while the estimate is
  // unchanged so that untouched lines round-trip byte for byte.
  std::string source_text;
};

// The two built-in pose variable types as a closed set, for the code that works on poses only
// (chordal initialization, the cycle-space solver, the hierarchy, the graph-structure analysis,
// covariances, simulation, trajectories, plots). A thin layer over the registry: a kind stands
// for the variable type of its tag, registered like any other (RegisterBuiltinFactors, see
// cairn/factors/pose_variables.h); points and plugin variables have no kind. Layouts
// (ambient / tangent size):
//   kSE2  VERTEX_SE2       [x y theta]              3 / 3
//   kSE3  VERTEX_SE3:QUAT  [x y z qx qy qz qw]      7 / 6
enum class VertexKind { kSE2, kSE3 };

inline constexpr char kVertexSE2Tag[] = "VERTEX_SE2";
inline constexpr char kVertexSE3Tag[] = "VERTEX_SE3:QUAT";

int AmbientSize(VertexKind kind);
int TangentSize(VertexKind kind);
const char* VertexKindName(VertexKind kind);  // "SE2", "SE3" (the variable types' names)
const char* VertexKindTag(VertexKind kind);   // kVertexSE2Tag, kVertexSE3Tag

// The kind of the pose variable type tagged `tag`; false (*kind untouched) for any other tag.
bool PoseKindOfTag(std::string_view tag, VertexKind* kind);
// True if `vertex` is a pose of `kind`.
bool IsPoseOfKind(const Vertex& vertex, VertexKind kind);
// The kind of `vertex`, or FailedPrecondition "<who> needs pose vertices, vertex 7 is
// VERTEX_XY" for a vertex of another variable type.
Status PoseKindOf(const Vertex& vertex, std::string_view who, VertexKind* kind);

}  // namespace cairn

#endif  // CAIRN_CORE_VERTEX_H_
