#include "cairn/core/factor.h"

namespace cairn {

bool IsBinaryFactor(const Factor& factor) { return factor.vertices.size() == 2; }

EdgeKind ClassifyEdge(const Factor& factor) {
  const VertexId a = factor.vertices[0];
  const VertexId b = factor.vertices[1];
  // Written without a - b, which overflows for ids of opposite sign near the int64 limits.
  return (a < b ? b - 1 == a : a - 1 == b) ? EdgeKind::kOdometry : EdgeKind::kLoopClosure;
}

}  // namespace cairn
