#include "cairn/core/atomic_file.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <random>

namespace cairn {
namespace {

std::string ErrnoText(int error) { return std::strerror(error); }

// Writes all of `content` to `fd`, retrying short writes and EINTR; false with errno set.
bool WriteAll(int fd, const std::string& content) {
  const char* data = content.data();
  size_t left = content.size();
  while (left > 0) {
    const ssize_t written = ::write(fd, data, left);
    if (written < 0 && errno == EINTR) continue;
    if (written == 0) errno = EIO;
    if (written <= 0) return false;
    data += written;
    left -= static_cast<size_t>(written);
  }
  return true;
}

std::string DirectoryOf(const std::string& path) {
  const size_t slash = path.rfind('/');
  return slash == std::string::npos ? "." : (slash == 0 ? "/" : path.substr(0, slash));
}

// An open file descriptor, closed with its scope.
struct Descriptor {
  int fd = -1;
  explicit Descriptor(int value) : fd(value) {}
  ~Descriptor() {
    if (fd >= 0) ::close(fd);
  }
  Descriptor(const Descriptor&) = delete;
  Descriptor& operator=(const Descriptor&) = delete;
};

// A device, FIFO or pipe (/dev/null, /dev/stdout) is written through as a stream. It is opened
// first and checked after (no window for the path to become a regular file in between);
// `*regular` says it was a regular file after all, untouched.
Status WriteThrough(const std::string& path, const std::string& content, bool* regular) {
  *regular = false;
  Descriptor out(::open(path.c_str(), O_WRONLY | O_CLOEXEC | O_NOCTTY));
  if (out.fd < 0) {
    const int error = errno;
    return Status::IoError(path + ": cannot open for writing: " + ErrnoText(error));
  }
  struct stat info;
  if (::fstat(out.fd, &info) == 0 && S_ISREG(info.st_mode)) {
    *regular = true;
    return Status::Ok();
  }
  if (!WriteAll(out.fd, content)) {
    const int error = errno;
    return Status::IoError(path + ": write failed: " + ErrnoText(error));
  }
  const int result = ::close(out.fd);
  out.fd = -1;
  if (result != 0) {
    const int error = errno;
    return Status::IoError(path + ": write failed: " + ErrnoText(error));
  }
  return Status::Ok();
}

// A new file in `directory` with a unique random name, created exclusively (O_EXCL, never
// through a link planted there) with mode 0666, so the kernel applies the umask and default ACLs.
int CreateTemporary(const std::string& directory, std::string* name) {
  std::random_device device;
  std::mt19937_64 random(static_cast<uint64_t>(device()) << 32 ^ device() ^ ::getpid());
  for (int attempt = 0; attempt < 100; ++attempt) {
    char suffix[17];
    std::snprintf(suffix, sizeof(suffix), "%016llx", static_cast<unsigned long long>(random()));
    *name = directory + "/.cairn-" + suffix;
    const int fd =
        ::open(name->c_str(), O_WRONLY | O_CREAT | O_EXCL | O_NOFOLLOW | O_CLOEXEC, 0666);
    if (fd >= 0 || errno != EEXIST) return fd;
  }
  errno = EEXIST;
  return -1;
}

}  // namespace

Status WriteFileAtomically(const std::string& path, const std::string& content) {
  if (path.empty()) return Status::InvalidArgument("an output path is empty");
  // What `path` names, looked up by the kernel (so a symbolic link is followed only where the
  // kernel's protections allow it, e.g. fs.protected_symlinks in sticky directories).
  std::string target = path;
  struct stat info;
  bool exists = false;
  {
    Descriptor named(::open(path.c_str(), O_PATH | O_CLOEXEC));
    if (named.fd >= 0) {
      if (::fstat(named.fd, &info) != 0) {
        const int error = errno;
        return Status::IoError(path + ": cannot inspect: " + ErrnoText(error));
      }
      exists = true;
      if (S_ISDIR(info.st_mode)) return Status::IoError(path + ": is a directory");
      if (!S_ISREG(info.st_mode)) {
        bool regular = false;
        CAIRN_RETURN_IF_ERROR(WriteThrough(path, content, &regular));
        if (!regular) return Status::Ok();
        if (::fstat(named.fd, &info) != 0 || !S_ISREG(info.st_mode))
          return Status::IoError(path + ": changed while being written");
      }
      // A link given as the output: its target is replaced, the link stays. The kernel's own
      // resolution of the open file names the target.
      struct stat link_info;
      if (::lstat(path.c_str(), &link_info) == 0 && S_ISLNK(link_info.st_mode)) {
        char resolved[4096];
        const std::string fd_path = "/proc/self/fd/" + std::to_string(named.fd);
        const ssize_t length = ::readlink(fd_path.c_str(), resolved, sizeof(resolved) - 1);
        if (length <= 0 || resolved[0] != '/')
          return Status::IoError(path + ": cannot resolve the symbolic link's target");
        target.assign(resolved, static_cast<size_t>(length));
      }
    } else {
      const int error = errno;
      struct stat link_info;
      if (::lstat(path.c_str(), &link_info) == 0 && S_ISLNK(link_info.st_mode)) {
        return Status::IoError(
            path + ": a symbolic link whose target cannot be opened: " + ErrnoText(error));
      }
      if (error != ENOENT) return Status::IoError(path + ": cannot open: " + ErrnoText(error));
    }
  }

  // A regular or new file: a temporary created exclusively beside the target, given the
  // replaced file's permission bits (not setuid/setgid) and, where allowed, its owner; synced,
  // then renamed into place.
  const std::string directory = DirectoryOf(target);
  std::string temporary;
  const int fd = CreateTemporary(directory, &temporary);
  if (fd < 0) {
    const int error = errno;
    return Status::IoError(path + ": cannot create a temporary file in " + directory + ": " +
                           ErrnoText(error));
  }
  if (exists) {
    (void)::fchown(fd, info.st_uid, info.st_gid);  // root only; best effort
    (void)::fchmod(fd, info.st_mode & 01777);      // best effort (some file systems refuse)
  }
  // The data reaches the disk (fsync) before the rename makes it visible under `path`.
  bool written = WriteAll(fd, content) && ::fsync(fd) == 0;
  int error = written ? 0 : errno;
  if (::close(fd) != 0 && written) {
    written = false;
    error = errno;
  }
  if (!written) {
    std::remove(temporary.c_str());
    return Status::IoError(path + ": write failed: " + ErrnoText(error));
  }
  if (std::rename(temporary.c_str(), target.c_str()) != 0) {
    error = errno;
    std::remove(temporary.c_str());
    return Status::IoError(path + ": cannot rename " + temporary +
                           " into place: " + ErrnoText(error));
  }
  // The rename itself is durable once the directory is synced (best effort: some file systems
  // do not allow opening a directory).
  const int directory_fd = ::open(directory.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (directory_fd >= 0) {
    ::fsync(directory_fd);
    ::close(directory_fd);
  }
  return Status::Ok();
}

}  // namespace cairn
