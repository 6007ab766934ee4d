#ifndef CAIRN_FACTORS_RELATIVE_POSE_SE3_H_
#define CAIRN_FACTORS_RELATIVE_POSE_SE3_H_

#include <memory>

#include <ceres/cost_function.h>
#include <Eigen/Core>

#include "cairn/core/factor_registry.h"
#include "cairn/core/pose.h"

namespace cairn {

// Tag of the 3D relative-pose factor (g2o's EDGE_SE3:QUAT): vertices [a b], measurement Z =
// [x y z qx qy qz qw] of b seen from a, information on the error [t, q.vec()].
inline constexpr char kRelativePoseSE3Tag[] = "EDGE_SE3:QUAT";

// The FactorType of kRelativePoseSE3Tag ("relative_pose_se3", vertices two VERTEX_SE3:QUAT, a
// relative pose: predicts either end from the other), registered by RegisterBuiltinFactors. The
// measurement's quaternion is normalized as a vertex's is (pose_variables.h); a zero one is
// rejected.
FactorType RelativePoseSE3Type();

// g2o's error: with D = Z^-1 * (Xa^-1 * Xb), e = [D.t, D.q.vec()] taking D.q with w >= 0;
// residual = U e with information = U^T U. Parameter blocks: Xa, Xb as [x y z qx qy qz qw].
std::unique_ptr<ceres::CostFunction> MakeRelativePoseSE3Cost(
    const SE3& measurement, const Eigen::Matrix<double, 6, 6>& information);

}  // namespace cairn

#endif  // CAIRN_FACTORS_RELATIVE_POSE_SE3_H_
