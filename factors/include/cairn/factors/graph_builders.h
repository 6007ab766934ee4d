#ifndef CAIRN_FACTORS_GRAPH_BUILDERS_H_
#define CAIRN_FACTORS_GRAPH_BUILDERS_H_

#include <Eigen/Core>

#include "cairn/core/pose.h"
#include "cairn/core/pose_graph.h"
#include "cairn/core/status.h"
#include "cairn/core/vertex.h"

// One line per vertex or built-in factor when a graph is built in code:
//
//   CAIRN_RETURN_IF_ERROR(cairn::AddPose(&graph, 0, cairn::SE2(0, 0, 0)));
//   CAIRN_RETURN_IF_ERROR(cairn::AddPose(&graph, 1, cairn::SE2(1, 0, 0)));
//   CAIRN_RETURN_IF_ERROR(cairn::AddRelativePose(&graph, 0, 1, cairn::SE2(1, 0, 0), information));
//
// Each builds the Factor of the built-in type (tag, measurement layout) and hands it to
// PoseGraph::AddFactor, which validates it as it validates a file's line; the graph's registry must
// hold the built-ins (RegisterBuiltinFactors). Information matrices are on the factor's error
// (see each factor's header): SE2 [x y theta], SE3 [t, q.vec()].
namespace cairn {

Status AddPose(PoseGraph* graph, VertexId id, const SE2& pose, bool fixed = false);
Status AddPose(PoseGraph* graph, VertexId id, const SE3& pose, bool fixed = false);

// EDGE_SE2 / EDGE_SE3:QUAT: `measurement` is X_j seen from X_i (X_i^-1 * X_j).
Status AddRelativePose(PoseGraph* graph, VertexId i, VertexId j, const SE2& measurement,
                       const Eigen::Matrix3d& information);
Status AddRelativePose(PoseGraph* graph, VertexId i, VertexId j, const SE3& measurement,
                       const Eigen::Matrix<double, 6, 6>& information);

// EDGE_PRIOR_SE2 / EDGE_SE3_PRIOR: the whole pose of `i` in the world frame.
Status AddPosePrior(PoseGraph* graph, VertexId i, const SE2& pose,
                    const Eigen::Matrix3d& information);
Status AddPosePrior(PoseGraph* graph, VertexId i, const SE3& pose,
                    const Eigen::Matrix<double, 6, 6>& information);

// EDGE_PRIOR_SE2_XY / EDGE_SE3_XYZ_PRIOR: the position of `i` in the world frame (GPS).
Status AddPositionPrior(PoseGraph* graph, VertexId i, const Eigen::Vector2d& position,
                        const Eigen::Matrix2d& information);
Status AddPositionPrior(PoseGraph* graph, VertexId i, const Eigen::Vector3d& position,
                        const Eigen::Matrix3d& information);

}  // namespace cairn

#endif  // CAIRN_FACTORS_GRAPH_BUILDERS_H_
