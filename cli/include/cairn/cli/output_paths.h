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

// InvalidArgument when an output names the same file as an input (both non-empty, compared as
// CheckDistinctOutputs compares; devices and FIFOs exempt): writing it would destroy the input,
// e.g. cairn_plot --output=map.g2o --input=map.g2o. Inputs are `{flag, path}` like outputs.
Status CheckOutputsAreNotInputs(const std::vector<std::pair<std::string, std::string>>& outputs,
                                const std::vector<std::pair<std::string, std::string>>& inputs);

// Both output checks (distinct, folders), as every tool runs them before any work.
Status CheckOutputs(const std::vector<std::pair<std::string, std::string>>& outputs);

}  // namespace cli
}  // namespace cairn

#endif  // CAIRN_CLI_OUTPUT_PATHS_H_
