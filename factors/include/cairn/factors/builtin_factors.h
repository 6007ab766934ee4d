#ifndef CAIRN_FACTORS_BUILTIN_FACTORS_H_
#define CAIRN_FACTORS_BUILTIN_FACTORS_H_

#include "cairn/core/factor_registry.h"
#include "cairn/core/status.h"

namespace cairn {

// Registers cairn's built-in factor types (EDGE_SE2, EDGE_SE3:QUAT) into `registry`, through the
// same FactorRegistry::Register a user's factor uses. Fails if a tag is already taken.
Status RegisterBuiltinFactors(FactorRegistry* registry);

}  // namespace cairn

#endif  // CAIRN_FACTORS_BUILTIN_FACTORS_H_
