#include "cairn/core/atomic_file.h"

#include <fcntl.h>
#include <unistd.h>
#include <cerrno>
#include <cstdio>
#include <cstring>

namespace cairn {
namespace {

std::string ErrnoText() { return std::strerror(errno); }

// Writes all of `content` to `fd`, retrying short writes and EINTR.
bool WriteAll(int fd, const std::string& content) {
  const char* data = content.data();
  size_t left = content.size();
  while (left > 0) {
    const ssize_t written = ::write(fd, data, left);
    if (written < 0 && errno == EINTR) continue;
    if (written <= 0) return false;
    data += written;
    left -= static_cast<size_t>(written);
  }
  return true;
}

}  // namespace

Status WriteFileAtomically(const std::string& path, const std::string& content) {
  const std::string temporary = path + ".tmp." + std::to_string(::getpid());
  const int fd = ::open(temporary.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0666);
  if (fd < 0)
    return Status::IoError(path + ": cannot open " + temporary + " for writing: " + ErrnoText());
  // The data reaches the disk (fsync) before the rename makes it visible under `path`.
  const bool written = WriteAll(fd, content) && ::fsync(fd) == 0;
  const std::string write_error = written ? "" : ErrnoText();
  if (::close(fd) != 0 || !written) {
    std::remove(temporary.c_str());
    return Status::IoError(path + ": write failed: " + (written ? ErrnoText() : write_error));
  }
  if (std::rename(temporary.c_str(), path.c_str()) != 0) {
    const std::string error = ErrnoText();
    std::remove(temporary.c_str());
    return Status::IoError(path + ": cannot rename " + temporary + " into place: " + error);
  }
  // The rename itself is durable once the directory is synced (best effort: some file systems
  // do not allow opening a directory).
  const size_t slash = path.rfind('/');
  const std::string directory =
      slash == std::string::npos ? "." : (slash == 0 ? "/" : path.substr(0, slash));
  const int directory_fd = ::open(directory.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (directory_fd >= 0) {
    ::fsync(directory_fd);
    ::close(directory_fd);
  }
  return Status::Ok();
}

}  // namespace cairn
