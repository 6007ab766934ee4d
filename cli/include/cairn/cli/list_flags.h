#ifndef CAIRN_CLI_LIST_FLAGS_H_
#define CAIRN_CLI_LIST_FLAGS_H_

#include <cstdint>
#include <string>
#include <vector>

#include "cairn/core/status.h"

namespace cairn {
namespace cli {

// Comma-separated list flags; `flag` is a flag's name without the dashes ("rotation_sigmas").

// The items of a comma-separated list flag: "a, b,,c " -> {"a", "b", "c"} (blanks around an
// item trimmed, empty items dropped, order and repeats kept).
std::vector<std::string> SplitList(const std::string& list);

// SplitList's items as numbers (decimal or exponent form) or base-10 integers; fails on the first
// item that is not one whole, naming --<flag> and the item.
Status ParseNumberList(const std::string& flag, const std::string& list,
                       std::vector<double>* values);
Status ParseIntegerList(const std::string& flag, const std::string& list,
                        std::vector<int64_t>* values);

}  // namespace cli
}  // namespace cairn

#endif  // CAIRN_CLI_LIST_FLAGS_H_
