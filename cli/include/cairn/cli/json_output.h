#ifndef CAIRN_CLI_JSON_OUTPUT_H_
#define CAIRN_CLI_JSON_OUTPUT_H_

#include <string>

#include <nlohmann/json.hpp>

#include "cairn/core/status.h"

namespace cairn {
namespace cli {

// The JSON an executable writes (--json and the like), keys in the order they were added.
using Json = nlohmann::ordered_json;

// `json` as text: nlohmann-json's compact form (numbers shortest round-trip exact, NaN and
// infinities null, invalid UTF-8 replaced), a top-level array one element per line (tables of
// rows diff and grep by line); ends with a newline.
std::string FormatJson(const Json& json);

// Writes FormatJson(json) to `path` atomically (cairn/core/atomic_file.h); an empty `path` (the
// flag unset) writes nothing.
Status WriteJson(const std::string& path, const Json& json);

}  // namespace cli
}  // namespace cairn

#endif  // CAIRN_CLI_JSON_OUTPUT_H_
