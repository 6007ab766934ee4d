#ifndef CAIRN_FACTORS_RELATIVE_POSE_SE2_H_
#define CAIRN_FACTORS_RELATIVE_POSE_SE2_H_

#include <memory>

#include <ceres/cost_function.h>
#include <Eigen/Core>

#include "cairn/core/factor_registry.h"
#include "cairn/core/pose.h"

namespace cairn {

// Tag of the planar relative-pose factor (g2o's EDGE_SE2): vertices [a b], measurement Z =
// [dx dy dtheta] of b seen from a, information on the error [dx dy dtheta].
inline constexpr char kRelativePoseSE2Tag[] = "EDGE_SE2";

// The FactorType of kRelativePoseSE2Tag ("relative_pose_se2", vertices two VERTEX_SE2, a
// relative pose: predicts either end from the other), registered by RegisterBuiltinFactors.
FactorType RelativePoseSE2Type();

// g2o's error: e = [t, wrap(theta)] of Z^-1 * (Xa^-1 * Xb); residual = U e with
// information = U^T U. Parameter blocks: Xa, Xb as [x y theta].
std::unique_ptr<ceres::CostFunction> MakeRelativePoseSE2Cost(const SE2& measurement,
                                                             const Eigen::Matrix3d& information);

}  // namespace cairn

#endif  // CAIRN_FACTORS_RELATIVE_POSE_SE2_H_
