#include "cairn/cli/json_output.h"

#include "cairn/core/atomic_file.h"

namespace cairn {
namespace cli {
namespace {

std::string Compact(const Json& json) {
  return json.dump(/*indent=*/-1, ' ', /*ensure_ascii=*/false, Json::error_handler_t::replace);
}

}  // namespace

std::string FormatJson(const Json& json) {
  if (!json.is_array() || json.empty()) return Compact(json) + "\n";
  std::string text = "[\n";
  for (size_t i = 0; i < json.size(); ++i) {
    text += "  " + Compact(json[i]) + (i + 1 < json.size() ? ",\n" : "\n");
  }
  return text + "]\n";
}

Status WriteJson(const std::string& path, const Json& json) {
  return path.empty() ? Status::Ok() : WriteFileAtomically(path, FormatJson(json));
}

}  // namespace cli
}  // namespace cairn
