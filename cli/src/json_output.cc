#include "cairn/cli/json_output.h"

#include <utility>

#include "cairn/core/atomic_file.h"
#include "cairn/version.h"

namespace cairn {
namespace cli {
namespace {

std::string Compact(const Json& json) {
  return json.dump(/*indent=*/-1, ' ', /*ensure_ascii=*/false, Json::error_handler_t::replace);
}

Status StampObject(const Json& object, Json* stamped) {
  if (!object.is_object()) {
    return Status::Internal("JSON output: " + std::string(object.type_name()) +
                            " where an object is expected");
  }
  const auto converged = object.find("converged");
  if (converged == object.end() || !converged->is_boolean()) {
    return Status::Internal("JSON output: an object without a boolean \"converged\"");
  }
  *stamped = {{"schema_version", CAIRN_JSON_SCHEMA_VERSION}};
  stamped->update(object);
  return Status::Ok();
}

}  // namespace

Status WithSchemaVersion(const Json& json, Json* stamped) {
  if (!json.is_array()) return StampObject(json, stamped);
  Json rows = Json::array();
  for (const Json& row : json) {
    Json stamped_row;
    CAIRN_RETURN_IF_ERROR(StampObject(row, &stamped_row));
    rows.push_back(std::move(stamped_row));
  }
  *stamped = std::move(rows);
  return Status::Ok();
}

std::string FormatJson(const Json& json) {
  if (!json.is_array() || json.empty()) return Compact(json) + "\n";
  std::string text = "[\n";
  for (size_t i = 0; i < json.size(); ++i) {
    text += "  " + Compact(json[i]) + (i + 1 < json.size() ? ",\n" : "\n");
  }
  return text + "]\n";
}

Status WriteJson(const std::string& path, const Json& json, AtomicFileSet* outputs) {
  Json stamped;
  const Status status = WithSchemaVersion(json, &stamped);
  if (!status.ok()) return path.empty() ? status : status.WithPrefix(path);
  return path.empty() ? Status::Ok() : WriteOrStage(outputs, path, FormatJson(stamped));
}

}  // namespace cli
}  // namespace cairn
