#ifndef CAIRN_CLI_FACTORS_H_
#define CAIRN_CLI_FACTORS_H_

#include <string>

#include "cairn/core/factor_registry.h"
#include "cairn/core/status.h"

namespace cairn {
namespace cli {

// An executable's factor types: the built-in factors, then the plugins of a --plugins flag
// (comma-separated shared libraries, cairn/core/factor_plugin.h; empty: none).
Status RegisterFactors(const std::string& plugins, FactorRegistry* registry);

}  // namespace cli
}  // namespace cairn

#endif  // CAIRN_CLI_FACTORS_H_
