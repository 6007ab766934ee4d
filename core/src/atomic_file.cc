#include "cairn/core/atomic_file.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>
#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <memory>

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

// The process's umask without changing it (umask(2) can only be read by setting it, which races
// with other threads creating files): Linux reports it in /proc/self/status; 022 if not.
mode_t CurrentUmask() {
  std::ifstream status("/proc/self/status");
  std::string line;
  while (std::getline(status, line)) {
    if (line.rfind("Umask:", 0) == 0)
      return static_cast<mode_t>(std::strtol(line.c_str() + 6, nullptr, 8));
  }
  return 022;
}

std::string DirectoryOf(const std::string& path) {
  const size_t slash = path.rfind('/');
  return slash == std::string::npos ? "." : (slash == 0 ? "/" : path.substr(0, slash));
}

// A device, FIFO or socket (e.g. /dev/null) is written through as a stream: there is no file to
// replace.
Status WriteThrough(const std::string& path, const std::string& target,
                    const std::string& content) {
  const int fd = ::open(target.c_str(), O_WRONLY | O_CLOEXEC | O_NOCTTY);
  if (fd < 0) return Status::IoError(path + ": cannot open for writing: " + ErrnoText());
  const bool written = WriteAll(fd, content);
  const std::string error = written ? "" : ErrnoText();
  if (::close(fd) != 0 || !written)
    return Status::IoError(path + ": write failed: " + (written ? ErrnoText() : error));
  return Status::Ok();
}

}  // namespace

Status WriteFileAtomically(const std::string& path, const std::string& content) {
  if (path.empty()) return Status::InvalidArgument("an output path is empty");
  // A symbolic link given as the output is followed: the file it names is replaced, the link
  // stays.
  std::string target = path;
  struct stat link_info;
  if (::lstat(path.c_str(), &link_info) == 0 && S_ISLNK(link_info.st_mode)) {
    std::unique_ptr<char, decltype(&std::free)> resolved(::realpath(path.c_str(), nullptr),
                                                         &std::free);
    if (resolved == nullptr) {
      return Status::IoError(path +
                             ": a symbolic link whose target cannot be resolved: " + ErrnoText());
    }
    target = resolved.get();
  }
  struct stat info;
  const bool exists = ::stat(target.c_str(), &info) == 0;
  if (exists && S_ISDIR(info.st_mode)) return Status::IoError(path + ": is a directory");
  if (exists && !S_ISREG(info.st_mode)) return WriteThrough(path, target, content);

  // A regular or new file: a temporary with a unique name, created exclusively (never through a
  // link planted beside it) in the same directory, given the existing file's mode and owner (a
  // new file: 0666 less the umask), synced, then renamed into place.
  std::string temporary = DirectoryOf(target) + "/.cairn-XXXXXX";
  const int fd = ::mkostemp(temporary.data(), O_CLOEXEC);
  if (fd < 0) {
    return Status::IoError(path + ": cannot create a temporary file in " + DirectoryOf(target) +
                           ": " + ErrnoText());
  }
  const mode_t mode = exists ? (info.st_mode & 07777) : (0666 & ~CurrentUmask());
  bool written = ::fchmod(fd, mode) == 0;
  if (written && exists) (void)::fchown(fd, info.st_uid, info.st_gid);  // as root; else a no-op
  // The data reaches the disk (fsync) before the rename makes it visible under `path`.
  written = written && WriteAll(fd, content) && ::fsync(fd) == 0;
  const std::string write_error = written ? "" : ErrnoText();
  if (::close(fd) != 0 || !written) {
    std::remove(temporary.c_str());
    return Status::IoError(path + ": write failed: " + (written ? ErrnoText() : write_error));
  }
  if (std::rename(temporary.c_str(), target.c_str()) != 0) {
    const std::string error = ErrnoText();
    std::remove(temporary.c_str());
    return Status::IoError(path + ": cannot rename " + temporary + " into place: " + error);
  }
  // The rename itself is durable once the directory is synced (best effort: some file systems
  // do not allow opening a directory).
  const int directory_fd = ::open(DirectoryOf(target).c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (directory_fd >= 0) {
    ::fsync(directory_fd);
    ::close(directory_fd);
  }
  return Status::Ok();
}

}  // namespace cairn
