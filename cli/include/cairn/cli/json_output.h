#ifndef CAIRN_CLI_JSON_OUTPUT_H_
#define CAIRN_CLI_JSON_OUTPUT_H_

#include <string>

#include <nlohmann/json.hpp>

#include "cairn/core/atomic_file.h"
#include "cairn/core/status.h"

namespace cairn {
namespace cli {

// The JSON an executable writes (--json and the like), keys in the order they were added.
using Json = nlohmann::ordered_json;

// `json` as text: nlohmann-json's compact form (numbers shortest round-trip exact, NaN and
// infinities null, invalid UTF-8 replaced), a top-level array one element per line (tables of
// rows diff and grep by line); ends with a newline.
std::string FormatJson(const Json& json);

// CAIRN_CLI_JSON_OF(source, field...): a Json object of the listed fields of `source`, each under
// its own name, in the order listed: CAIRN_CLI_JSON_OF(summary, iterations, termination) is
// {"iterations": summary.iterations, "termination": summary.termination}.
#define CAIRN_CLI_JSON_OF(source, ...)                                            \
  ([](const auto& cairn_cli_object) {                                             \
    ::cairn::cli::Json cairn_cli_json = ::cairn::cli::Json::object();             \
    NLOHMANN_JSON_EXPAND(NLOHMANN_JSON_PASTE(CAIRN_CLI_JSON_MEMBER, __VA_ARGS__)) \
    return cairn_cli_json;                                                        \
  }(source))
#define CAIRN_CLI_JSON_MEMBER(field) cairn_cli_json[#field] = cairn_cli_object.field;

// CAIRN_CLI_JSON_FIELDS(Type, field...): defines to_json(Json&, const Type&) as CAIRN_CLI_JSON_OF
// of the listed fields (as nlohmann-json's NLOHMANN_DEFINE_TYPE_NON_INTRUSIVE does for
// nlohmann::json, whose keys are sorted). At Type's namespace scope; then `Json json = row;` and
// `Json(rows)` for a vector of rows work.
#define CAIRN_CLI_JSON_FIELDS(Type, ...)                             \
  inline void to_json(::cairn::cli::Json& json, const Type& value) { \
    json = CAIRN_CLI_JSON_OF(value, __VA_ARGS__);                    \
  }

// The convention of every JSON file an executable writes (docs/tools.md, "JSON files"): an
// object, or an array of objects (rows); each object starts with "schema_version":
// CAIRN_JSON_SCHEMA_VERSION (cairn/version.h) and holds a boolean "converged", true when every
// iterative solve behind its numbers ended in convergence (or it has none).
// WithSchemaVersion returns `json` with "schema_version" put first in each object; it fails, naming
// the key, for any other shape or an object without a boolean "converged".
Status WithSchemaVersion(const Json& json, Json* stamped);

// Writes FormatJson of WithSchemaVersion(json) to `path` atomically (cairn/core/atomic_file.h);
// an empty `path` (the flag unset) writes nothing. Fails as WithSchemaVersion does, writing
// nothing. With `outputs`, staged there instead (published by its Commit,
// cairn/core/atomic_file.h).
Status WriteJson(const std::string& path, const Json& json, AtomicFileSet* outputs = nullptr);

}  // namespace cli
}  // namespace cairn

#endif  // CAIRN_CLI_JSON_OUTPUT_H_
