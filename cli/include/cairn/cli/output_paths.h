#ifndef CAIRN_CLI_OUTPUT_PATHS_H_
#define CAIRN_CLI_OUTPUT_PATHS_H_

#include <string>
#include <utility>
#include <vector>

#include "cairn/core/status.h"

namespace cairn {
namespace cli {

// A tool's output flags and their paths, e.g. {{"output", "x.g2o"}, {"summary_json", "x.g2o"}}:
// InvalidArgument when two non-empty ones name the same file (compared as absolute paths with
// `.`, `..` and existing symbolic links resolved), so that one output never silently overwrites
// another; a device or FIFO (e.g. /dev/null) may take several; a dangling symbolic link is
// refused. Checked before any work.
Status CheckDistinctOutputs(const std::vector<std::pair<std::string, std::string>>& outputs);

}  // namespace cli
}  // namespace cairn

#endif  // CAIRN_CLI_OUTPUT_PATHS_H_
