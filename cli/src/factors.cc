#include "cairn/cli/factors.h"

#include "cairn/core/factor_plugin.h"
#include "cairn/factors/builtin_factors.h"

namespace cairn {
namespace cli {

Status RegisterFactors(const std::string& plugins, FactorRegistry* registry) {
  CAIRN_RETURN_IF_ERROR(RegisterBuiltinFactors(registry));
  return LoadFactorPlugins(plugins, registry);
}

}  // namespace cli
}  // namespace cairn
