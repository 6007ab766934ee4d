#ifndef CAIRN_FACTORS_POINT_OBSERVATION_H_
#define CAIRN_FACTORS_POINT_OBSERVATION_H_

#include <memory>

#include <ceres/cost_function.h>
#include <Eigen/Core>

#include "cairn/core/factor_registry.h"

namespace cairn {

// Point landmarks seen from a pose (point_variables.h). Tags, line layouts and errors are g2o's,
// so chi2 matches g2o's. Registered by RegisterBuiltinFactors.

// g2o's EDGE_SE2_XY (EdgeSE2PointXY, g2o/types/slam2d/edge_se2_pointxy.{h,cpp}, registered in
// types_slam2d.cpp): a point landmark seen from a planar pose. Vertices [pose i (VERTEX_SE2),
// point j (VERTEX_XY)]. Line: "EDGE_SE2_XY i j x y" + 3 upper-triangle information entries.
// Measurement z = the point in pose i's frame (metres). Error e = R_i^T (p_j - t_i) - z (metres,
// pose i's frame). predict_forward places the point at t_i + R_i z; nothing predicts the pose.
inline constexpr char kPointObservationSE2Tag[] = "EDGE_SE2_XY";

FactorType PointObservationSE2Type();

// Cost with residual = U e, information = U^T U, analytic Jacobians. Parameter blocks: the pose
// as [x y theta], the point as [x y].
std::unique_ptr<ceres::CostFunction> MakePointObservationSE2Cost(
    const Eigen::Vector2d& measurement, const Eigen::Matrix2d& information);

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

#endif  // CAIRN_FACTORS_POINT_OBSERVATION_H_
