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

// InvalidArgument naming the flag when a non-empty output's folder does not exist, is not a
// folder, or cannot be written into (an existing device or FIFO output is written through and
// needs none), so that a run does not write its first outputs and then fail on a later one.
Status CheckOutputFolders(const std::vector<std::pair<std::string, std::string>>& outputs);

// Both checks, as every tool runs them before any work.
Status CheckOutputs(const std::vector<std::pair<std::string, std::string>>& outputs);

}  // namespace cli
}  // namespace cairn

#endif  // CAIRN_CLI_OUTPUT_PATHS_H_
