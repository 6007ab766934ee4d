#ifndef CAIRN_FACTORS_POSITION_PRIOR_H_
#define CAIRN_FACTORS_POSITION_PRIOR_H_

#include <memory>

#include <ceres/cost_function.h>
#include <Eigen/Core>

#include "cairn/core/factor_registry.h"

namespace cairn {

// Position-only priors: a global position measurement z of one pose vertex, its rotation left
// alone (GPS, a localizer's position fix on an aerial image). Tags, line layouts and errors are
// g2o's, so chi2 matches g2o's. They pin the gauge only on enough vertices
// (FactorType::position_only, Optimize).

// g2o's EDGE_PRIOR_SE2_XY (EdgeSE2XYPrior, g2o/types/slam2d/edge_se2_xyprior.{h,cpp},
// registered in types_slam2d.cpp). Line: "EDGE_PRIOR_SE2_XY id x y" + 3 upper-triangle
// information entries. Error e = t_x - z (metres, world frame).
inline constexpr char kPositionPriorSE2Tag[] = "EDGE_PRIOR_SE2_XY";

// g2o's EDGE_SE3_XYZ_PRIOR (EdgeSE3XYZPrior, g2o/types/slam3d/edge_se3_xyzprior.{h,cpp},
// registered in types_slam3d.cpp). Line: "EDGE_SE3_XYZ_PRIOR id offset_id x y z" + 6
// upper-triangle information entries; offset_id must be 0 (as for EDGE_SE3_PRIOR; g2o's error
// ignores the offset anyway). Error e = t_x - z (metres, world frame).
inline constexpr char kPositionPriorSE3Tag[] = "EDGE_SE3_XYZ_PRIOR";

// The FactorTypes of kPositionPriorSE2Tag ("position_prior_se2", on VERTEX_SE2) and
// kPositionPriorSE3Tag ("position_prior_se3", on VERTEX_SE3:QUAT, carries the offset id),
// absolute and position_only: each predicts its pose's position as the measurement. Registered by
// RegisterBuiltinFactors.
FactorType PositionPriorSE2Type();
FactorType PositionPriorSE3Type();

// Cost with residual = U e, information = U^T U. Parameter block: X as [x y theta].
std::unique_ptr<ceres::CostFunction> MakePositionPriorSE2Cost(const Eigen::Vector2d& measurement,
                                                              const Eigen::Matrix2d& information);

// Cost with residual = U e, information = U^T U. Parameter block: X as [x y z qx qy qz qw].
std::unique_ptr<ceres::CostFunction> MakePositionPriorSE3Cost(const Eigen::Vector3d& measurement,
                                                              const Eigen::Matrix3d& information);

}  // namespace cairn

#endif  // CAIRN_FACTORS_POSITION_PRIOR_H_
