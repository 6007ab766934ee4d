#include "cairn/core/factor.h"

#include <utility>

namespace cairn {

Factor MakeFactor(std::string tag, std::vector<VertexId> vertices, std::vector<double> measurement,
                  Eigen::MatrixXd information) {
  Factor factor;
  factor.tag = std::move(tag);
  factor.vertices = std::move(vertices);
  factor.measurement = std::move(measurement);
  factor.information = std::move(information);
  return factor;
}

bool IsBinaryFactor(const Factor& factor) { return factor.vertices.size() == 2; }

EdgeKind ClassifyEdge(const Factor& factor) {
  const VertexId a = factor.vertices[0];
  const VertexId b = factor.vertices[1];
  // Written without a - b, which overflows for ids of opposite sign near the int64 limits.
  return (a < b ? b - 1 == a : a - 1 == b) ? EdgeKind::kOdometry : EdgeKind::kLoopClosure;
}

}  // namespace cairn
