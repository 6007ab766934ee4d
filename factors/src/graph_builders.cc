#include "cairn/factors/graph_builders.h"

#include <string>
#include <utility>
#include <vector>

#include "cairn/factors/pose_prior.h"
#include "cairn/factors/position_prior.h"
#include "cairn/factors/relative_pose_se2.h"
#include "cairn/factors/relative_pose_se3.h"

namespace cairn {
namespace {

Status AddBuiltin(PoseGraph* graph, const char* tag, std::vector<VertexId> vertices,
                  std::vector<double> measurement, const Eigen::MatrixXd& information) {
  return graph->AddFactor(
      MakeFactor(tag, std::move(vertices), std::move(measurement), information));
}

std::vector<double> ValuesOf(const SE2& pose) {
  std::vector<double> values(3);
  pose.ToArray(values.data());
  return values;
}

std::vector<double> ValuesOf(const SE3& pose) {
  std::vector<double> values(7);
  pose.ToArray(values.data());
  return values;
}

}  // namespace

Status AddPose(PoseGraph* graph, VertexId id, const SE2& pose, bool fixed) {
  return graph->AddVertex(id, VertexKind::kSE2, ValuesOf(pose).data(), fixed);
}

Status AddPose(PoseGraph* graph, VertexId id, const SE3& pose, bool fixed) {
  return graph->AddVertex(id, VertexKind::kSE3, ValuesOf(pose).data(), fixed);
}

Status AddRelativePose(PoseGraph* graph, VertexId i, VertexId j, const SE2& measurement,
                       const Eigen::Matrix3d& information) {
  return AddBuiltin(graph, kRelativePoseSE2Tag, {i, j}, ValuesOf(measurement), information);
}

Status AddRelativePose(PoseGraph* graph, VertexId i, VertexId j, const SE3& measurement,
                       const Eigen::Matrix<double, 6, 6>& information) {
  return AddBuiltin(graph, kRelativePoseSE3Tag, {i, j}, ValuesOf(measurement), information);
}

Status AddPosePrior(PoseGraph* graph, VertexId i, const SE2& pose,
                    const Eigen::Matrix3d& information) {
  return AddBuiltin(graph, kPosePriorSE2Tag, {i}, ValuesOf(pose), information);
}

Status AddPosePrior(PoseGraph* graph, VertexId i, const SE3& pose,
                    const Eigen::Matrix<double, 6, 6>& information) {
  return AddBuiltin(graph, kPosePriorSE3Tag, {i}, ValuesOf(pose), information);
}

Status AddPositionPrior(PoseGraph* graph, VertexId i, const Eigen::Vector2d& position,
                        const Eigen::Matrix2d& information) {
  return AddBuiltin(graph, kPositionPriorSE2Tag, {i}, {position.x(), position.y()}, information);
}

Status AddPositionPrior(PoseGraph* graph, VertexId i, const Eigen::Vector3d& position,
                        const Eigen::Matrix3d& information) {
  return AddBuiltin(graph, kPositionPriorSE3Tag, {i}, {position.x(), position.y(), position.z()},
                    information);
}

}  // namespace cairn
