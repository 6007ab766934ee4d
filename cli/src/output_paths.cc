#include "cairn/cli/output_paths.h"

#include <sys/stat.h>
#include <unistd.h>

#include <filesystem>
#include <system_error>

#include "cairn/core/atomic_file.h"

namespace cairn {
namespace cli {
namespace {

// A device or FIFO (/dev/null, /dev/stdout) takes any number of streams and is no file to lose.
bool IsStream(const std::string& path) {
  // A standard stream is written through its descriptor; redirected to a regular file it is
  // that file (resolved below through /proc/self/fd).
  const int fd = StandardStreamDescriptor(path);
  if (fd >= 0) {
    struct stat info;
    return ::fstat(fd, &info) != 0 || !S_ISREG(info.st_mode);
  }
  std::error_code error;
  const std::filesystem::file_status status = std::filesystem::status(path, error);
  return !error && std::filesystem::exists(status) && !std::filesystem::is_regular_file(status) &&
         !std::filesystem::is_directory(status);
}

// `path` absolute, with `.`, `..` and existing links resolved.
std::filesystem::path Resolved(const std::string& path) {
  // Absolute first: weakly_canonical keeps a path relative when none of it exists yet, and
  // "x" and "./x" must compare equal.
  std::error_code error;
  const std::filesystem::path absolute = std::filesystem::absolute(path, error).lexically_normal();
  std::filesystem::path resolved = std::filesystem::weakly_canonical(absolute, error);
  if (error) resolved = absolute;
  return resolved;
}

}  // namespace

Status CheckDistinctOutputs(const std::vector<std::pair<std::string, std::string>>& outputs) {
  std::vector<std::pair<std::string, std::filesystem::path>> seen;
  for (const auto& [flag, path] : outputs) {
    if (path.empty()) continue;
    std::error_code error;
    // A link to a file not there yet would be resolved only once another output created it.
    if (std::filesystem::is_symlink(std::filesystem::symlink_status(path, error)) &&
        !std::filesystem::exists(std::filesystem::status(path, error))) {
      return Status::InvalidArgument("--" + flag + "=" + path +
                                     ": a symbolic link to a file that does not exist");
    }
    if (IsStream(path)) continue;
    const std::filesystem::path resolved = Resolved(path);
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

Status CheckOutputFolders(const std::vector<std::pair<std::string, std::string>>& outputs) {
  for (const auto& [flag, path] : outputs) {
    if (path.empty()) continue;
    std::error_code error;
    const std::filesystem::file_status target = std::filesystem::status(path, error);
    if (std::filesystem::is_character_file(target) || std::filesystem::is_fifo(target)) continue;
    const std::filesystem::path parent = std::filesystem::path(path).parent_path();
    const std::string folder = parent.empty() ? "." : parent.string();
    if (!std::filesystem::is_directory(folder, error)) {
      return Status::InvalidArgument("--" + flag + "=" + path + ": folder " + folder +
                                     " does not exist");
    }
    if (access(folder.c_str(), W_OK | X_OK) != 0) {
      return Status::InvalidArgument("--" + flag + "=" + path + ": folder " + folder +
                                     " is not writable");
    }
  }
  return Status::Ok();
}

Status CheckOutputsAreNotInputs(const std::vector<std::pair<std::string, std::string>>& outputs,
                                const std::vector<std::pair<std::string, std::string>>& inputs) {
  for (const auto& [input_flag, input] : inputs) {
    if (input.empty() || IsStream(input)) continue;
    const std::filesystem::path input_file = Resolved(input);
    for (const auto& [output_flag, output] : outputs) {
      if (output.empty() || IsStream(output) || Resolved(output) != input_file) continue;
      return Status::InvalidArgument("--" + output_flag + " and --" + input_flag +
                                     " name the same file (" + output +
                                     "): writing it would destroy the input");
    }
  }
  return Status::Ok();
}

Status CheckOutputs(const std::vector<std::pair<std::string, std::string>>& outputs) {
  CAIRN_RETURN_IF_ERROR(CheckDistinctOutputs(outputs));
  return CheckOutputFolders(outputs);
}

}  // namespace cli
}  // namespace cairn
