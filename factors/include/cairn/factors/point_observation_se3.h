#ifndef CAIRN_FACTORS_POINT_OBSERVATION_SE3_H_
#define CAIRN_FACTORS_POINT_OBSERVATION_SE3_H_

#include <memory>

#include <ceres/cost_function.h>
#include <Eigen/Core>

#include "cairn/core/factor_registry.h"

namespace cairn {

// g2o's EDGE_SE3_TRACKXYZ (EdgeSE3PointXYZ, g2o/types/slam3d/edge_se3_pointxyz.{h,cpp},
// registered in types_slam3d.cpp): a point landmark seen from a 3D pose. Vertices [pose i
// (VERTEX_SE3:QUAT), point j (VERTEX_TRACKXYZ)]. Line: "EDGE_SE3_TRACKXYZ i j offset_id x y z"
// + 6 upper-triangle information entries. g2o's error is that of (X_i * offset)^-1 p_j - z;
// cairn has no sensor offsets, so offset_id must be 0, the identity (carries_se3_offset, as for
// EDGE_SE3_PRIOR). Measurement z = the point in pose i's frame (metres). Error e = X_i^-1 p_j - z
// = R_i^T (p_j - t_i) - z. predict_forward places the point at t_i + R_i z.
inline constexpr char kPointObservationSE3Tag[] = "EDGE_SE3_TRACKXYZ";

FactorType PointObservationSE3Type();

// Cost with residual = U e, information = U^T U (autodiff). Parameter blocks: the pose as
// [x y z qx qy qz qw] (unit quaternion, kept so by the SE3 manifold), the point as [x y z].
std::unique_ptr<ceres::CostFunction> MakePointObservationSE3Cost(
    const Eigen::Vector3d& measurement, const Eigen::Matrix3d& information);

}  // namespace cairn

#endif  // CAIRN_FACTORS_POINT_OBSERVATION_SE3_H_
