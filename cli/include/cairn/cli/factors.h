#ifndef CAIRN_CLI_FACTORS_H_
#define CAIRN_CLI_FACTORS_H_

#include <string>

#include "cairn/core/factor_registry.h"
#include "cairn/core/status.h"

namespace cairn {
namespace cli {

// An executable's variable and factor types: the built-in ones, then the plugins of a --plugins
// flag (comma-separated shared libraries, cairn/core/factor_plugin.h; empty: none).
Status RegisterFactors(const std::string& plugins, FactorRegistry* registry);

}  // namespace cli
}  // namespace cairn

#endif  // CAIRN_CLI_FACTORS_H_
