#ifndef CAIRN_EXAMPLES_RANGE_BEACON_RANGE_BEACON_H_
#define CAIRN_EXAMPLES_RANGE_BEACON_RANGE_BEACON_H_

#include <memory>

#include <ceres/cost_function.h>

#include "cairn/core/factor_registry.h"
#include "cairn/core/status.h"
#include "cairn/core/variable_type.h"

// A user's variable type and a factor on it, written the way the built-ins are: radio beacons at
// unknown, fixed places in the plane (a variable type cairn does not have) and a robot's range
// measurements to them. Nothing in cairn knows them; they are registered in code
// (RegisterRangeBeacon) or loaded as a plugin (range_beacon_plugin.cc,
// cairn_optimize --plugins=range_beacon_plugin.so --input=beacon_walk.g2o).
namespace cairn_examples {

// "VERTEX_BEACON id x y": a beacon's position in the world frame, metres. Euclidean (no
// manifold); it does not hold the gauge (a pose does).
inline constexpr char kBeaconTag[] = "VERTEX_BEACON";

// "EDGE_SE2_RANGE i j r" + 1 information entry: the range r (metres) from pose i (VERTEX_SE2) to
// beacon j. Error e = |p_j - t_i| - r (metres). No prediction: a range does not say where the
// beacon is, so its estimate comes from the file.
inline constexpr char kRangeTag[] = "EDGE_SE2_RANGE";

cairn::VariableType BeaconVariableType();
cairn::FactorType RangeFactorType();

// Cost with residual sqrt(information) * e, analytic Jacobians. Parameter blocks: the pose as
// [x y theta], the beacon as [x y]. At zero distance the Jacobian is taken as zero.
std::unique_ptr<ceres::CostFunction> MakeRangeCost(double range, double information);

// Registers both; fails if a tag is taken.
cairn::Status RegisterRangeBeacon(cairn::FactorRegistry* registry);

}  // namespace cairn_examples

#endif  // CAIRN_EXAMPLES_RANGE_BEACON_RANGE_BEACON_H_
