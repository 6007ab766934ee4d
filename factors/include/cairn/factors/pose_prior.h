#ifndef CAIRN_FACTORS_POSE_PRIOR_H_
#define CAIRN_FACTORS_POSE_PRIOR_H_

#include <memory>

#include <ceres/cost_function.h>
#include <Eigen/Core>

#include "cairn/core/factor_registry.h"
#include "cairn/core/pose.h"

namespace cairn {

// Full pose priors: a global pose measurement Z of one vertex (an aerial-image or map localizer,
// a known start pose). Tags, line layouts and errors are g2o's, so chi2 matches g2o's.

// g2o's EDGE_PRIOR_SE2 (EdgeSE2Prior, g2o/types/slam2d/edge_se2_prior.{h,cpp}, registered in
// types_slam2d.cpp). Line: "EDGE_PRIOR_SE2 id x y theta" + 6 upper-triangle information entries.
// Error e = [t, wrap(theta)] of Z^-1 * X, i.e. [R(theta_z)^T (t_x - t_z), wrap(theta_x - theta_z)]
// (metres in the measurement's frame, radians).
inline constexpr char kPosePriorSE2Tag[] = "EDGE_PRIOR_SE2";

// g2o's EDGE_SE3_PRIOR (EdgeSE3Prior, g2o/types/slam3d/edge_se3_prior.{h,cpp}, registered in
// types_slam3d.cpp). Line: "EDGE_SE3_PRIOR id offset_id x y z qx qy qz qw" + 21 upper-triangle
// information entries. g2o's error is that of Z^-1 * (X * offset); cairn has no sensor offsets, so
// offset_id must be 0 and offset 0 is the identity (a PARAMS_SE3OFFSET line defining it otherwise
// is rejected; see g2o_io.cc). Error e = [D.t, D.q.vec()] of D = Z^-1 * X with D.q.w >= 0.
inline constexpr char kPosePriorSE3Tag[] = "EDGE_SE3_PRIOR";

// The FactorTypes of kPosePriorSE2Tag ("pose_prior_se2", on VERTEX_SE2) and kPosePriorSE3Tag
// ("pose_prior_se3", on VERTEX_SE3:QUAT, carries the offset id, its measurement's quaternion
// normalized as a vertex's is), absolute: each predicts its pose as the measurement. Registered
// by RegisterBuiltinFactors.
FactorType PosePriorSE2Type();
FactorType PosePriorSE3Type();

// Cost with residual = U e, information = U^T U. Parameter block: X as [x y theta].
std::unique_ptr<ceres::CostFunction> MakePosePriorSE2Cost(const SE2& measurement,
                                                          const Eigen::Matrix3d& information);

// Cost with residual = U e, information = U^T U. Parameter block: X as [x y z qx qy qz qw]
// (unit quaternion, kept so by the SE3 manifold). Z's quaternion is normalized here.
std::unique_ptr<ceres::CostFunction> MakePosePriorSE3Cost(
    const SE3& measurement, const Eigen::Matrix<double, 6, 6>& information);

}  // namespace cairn

#endif  // CAIRN_FACTORS_POSE_PRIOR_H_
