#ifndef CAIRN_EXAMPLES_CUSTOM_FACTOR_PLANAR_MOTION_H_
#define CAIRN_EXAMPLES_CUSTOM_FACTOR_PLANAR_MOTION_H_

#include <memory>

#include <ceres/cost_function.h>
#include <Eigen/Core>

#include "cairn/core/factor_registry.h"
#include "cairn/core/status.h"

// A user's factor: its error functor (planar_motion_error.h) made into a FactorType by
// cairn::AutoDiffFactorType and registered into a FactorRegistry. Nothing in cairn knows it;
// it is registered in code (planar_motion_example.cc, examples/embed) or loaded as a plugin
// (planar_motion_plugin.cc, cairn_optimize --plugins=planar_motion_plugin.so).
namespace cairn_examples {

// File tag of the planar-motion constraint between two SE3 poses (see PlanarMotionError):
//   EDGE_SE3_PLANAR id_a id_b  upper triangle of the 3x3 information on [dz, up_x, up_y]
// No measurement: the flat floor is the measurement.
inline constexpr char kPlanarMotionTag[] = "EDGE_SE3_PLANAR";

// Cost with residual U e, information = U^T U (symmetric positive definite, checked by PoseGraph
// before this is called). Parameter blocks: Xa, Xb as [x y z qx qy qz qw].
std::unique_ptr<ceres::CostFunction> MakePlanarMotionCost(const Eigen::Matrix3d& information);

// Its FactorType: vertices [SE3 SE3], measurement_size 0, error_size 3, default file layout.
cairn::FactorType PlanarMotionFactorType();

// Registers it; fails if the tag is taken.
cairn::Status RegisterPlanarMotionFactor(cairn::FactorRegistry* registry);

}  // namespace cairn_examples

#endif  // CAIRN_EXAMPLES_CUSTOM_FACTOR_PLANAR_MOTION_H_
