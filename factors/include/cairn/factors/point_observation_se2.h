#ifndef CAIRN_FACTORS_POINT_OBSERVATION_SE2_H_
#define CAIRN_FACTORS_POINT_OBSERVATION_SE2_H_

#include <memory>

#include <ceres/cost_function.h>
#include <Eigen/Core>

#include "cairn/core/factor_registry.h"

namespace cairn {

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

}  // namespace cairn

#endif  // CAIRN_FACTORS_POINT_OBSERVATION_SE2_H_
