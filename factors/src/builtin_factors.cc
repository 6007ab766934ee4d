#include "cairn/factors/builtin_factors.h"

#include <initializer_list>

#include "cairn/factors/loop_cycle.h"
#include "cairn/factors/point_observation.h"
#include "cairn/factors/point_variables.h"
#include "cairn/factors/pose_prior.h"
#include "cairn/factors/pose_variables.h"
#include "cairn/factors/position_prior.h"
#include "cairn/factors/relative_pose_se2.h"
#include "cairn/factors/relative_pose_se3.h"

namespace cairn {

// Each type's descriptor is in its own file (the header named beside it in builtin_factors.h).
Status RegisterBuiltinFactors(FactorRegistry* registry) {
  for (VariableType (*variable)() :
       {PoseSE2VariableType, PoseSE3VariableType, PointXYVariableType, PointXYZVariableType}) {
    CAIRN_RETURN_IF_ERROR(registry->Register(variable()));
  }
  for (FactorType (*factor)() :
       {RelativePoseSE2Type, RelativePoseSE3Type, PosePriorSE2Type, PosePriorSE3Type,
        PositionPriorSE2Type, PositionPriorSE3Type, PointObservationSE2Type,
        PointObservationSE3Type, LoopCycleSE2Type, LoopCycleSE3Type}) {
    CAIRN_RETURN_IF_ERROR(registry->Register(factor()));
  }
  return Status::Ok();
}

}  // namespace cairn
