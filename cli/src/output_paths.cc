#include "cairn/cli/output_paths.h"

#include <filesystem>
#include <system_error>

namespace cairn {
namespace cli {

Status CheckDistinctOutputs(const std::vector<std::pair<std::string, std::string>>& outputs) {
  std::vector<std::pair<std::string, std::filesystem::path>> seen;
  for (const auto& [flag, path] : outputs) {
    if (path.empty()) continue;
    std::error_code error;
    // A device or FIFO (/dev/null) takes any number of streams.
    const std::filesystem::file_status status = std::filesystem::status(path, error);
    if (!error && std::filesystem::exists(status) && !std::filesystem::is_regular_file(status) &&
        !std::filesystem::is_directory(status)) {
      continue;
    }
    std::filesystem::path resolved = std::filesystem::weakly_canonical(path, error);
    if (error) resolved = std::filesystem::absolute(path, error).lexically_normal();
    for (const auto& [other_flag, other] : seen) {
      if (other == resolved) {
        return Status::InvalidArgument("--" + other_flag + " and --" + flag +
                                       " name the same file (" + path +
                                       "): one would overwrite the other");
      }
    }
    seen.emplace_back(flag, resolved);
  }
  return Status::Ok();
}

}  // namespace cli
}  // namespace cairn
