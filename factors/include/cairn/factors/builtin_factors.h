#ifndef CAIRN_FACTORS_BUILTIN_FACTORS_H_
#define CAIRN_FACTORS_BUILTIN_FACTORS_H_

#include "cairn/core/factor_registry.h"
#include "cairn/core/status.h"

namespace cairn {

// Registers cairn's built-in variable and factor types into `registry`, through the same
// FactorRegistry::Register a user's types use. Each type's descriptor (a function returning its
// VariableType or FactorType) is declared in the header named beside it. Variables: the poses
// VERTEX_SE2 and VERTEX_SE3:QUAT (pose_variables.h), the points VERTEX_XY and VERTEX_TRACKXYZ
// (point_variables.h). Factors: the relative poses EDGE_SE2 (relative_pose_se2.h) and
// EDGE_SE3:QUAT (relative_pose_se3.h), the absolute pose priors EDGE_PRIOR_SE2 and EDGE_SE3_PRIOR
// (pose_prior.h), the absolute position priors EDGE_PRIOR_SE2_XY and EDGE_SE3_XYZ_PRIOR
// (position_prior.h), the point observations EDGE_SE2_XY and EDGE_SE3_TRACKXYZ
// (point_observation.h), and the cycle-space loop-cycle factors LOOP_CYCLE_SE2 / LOOP_CYCLE_SE3
// (loop_cycle.h). Fails if a tag is already taken.
Status RegisterBuiltinFactors(FactorRegistry* registry);

}  // namespace cairn

#endif  // CAIRN_FACTORS_BUILTIN_FACTORS_H_
