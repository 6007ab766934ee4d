#include "cairn/core/atomic_file.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>
#include <algorithm>
#include <cerrno>
#include <climits>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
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

// Writes `content` to the open descriptor `fd` of a standard stream, after what the process's
// stdio has buffered for it.
Status WriteToDescriptor(const std::string& path, int fd, const std::string& content) {
  if (fd == STDOUT_FILENO) std::fflush(stdout);
  if (fd == STDERR_FILENO) std::fflush(stderr);
  if (!WriteAll(fd, content)) {
    const int error = errno;
    return Status::IoError(path + ": write failed: " + ErrnoText(error));
  }
  return Status::Ok();
}

// The absolute path of the regular file open as `fd` (its /proc/self/fd link), or "" when it is
// not a regular file.
std::string FileOfDescriptor(int fd) {
  struct stat info;
  if (::fstat(fd, &info) != 0 || !S_ISREG(info.st_mode)) return "";
  char resolved[4096];
  const std::string fd_path = "/proc/self/fd/" + std::to_string(fd);
  const ssize_t length = ::readlink(fd_path.c_str(), resolved, sizeof(resolved) - 1);
  return length > 0 && resolved[0] == '/' ? std::string(resolved, static_cast<size_t>(length)) : "";
}

// `directory`'s absolute path with links resolved, or `directory` itself when it cannot be.
std::string ResolvedDirectory(const std::string& directory) {
  char resolved[PATH_MAX];
  return ::realpath(directory.c_str(), resolved) != nullptr ? std::string(resolved) : directory;
}

// A name in `directory` not taken yet: `.cairn-` and 16 random hex digits.
std::string RandomName(const std::string& directory) {
  static thread_local std::mt19937_64 random = [] {
    std::random_device device;
    return std::mt19937_64(static_cast<uint64_t>(device()) << 32 ^ device() ^ ::getpid());
  }();
  char suffix[17];
  std::snprintf(suffix, sizeof(suffix), "%016llx", static_cast<unsigned long long>(random()));
  return directory + "/.cairn-" + suffix;
}

// A new file in `directory` with a unique random name, created exclusively (O_EXCL, never
// through a link planted there) with mode 0666, so the kernel applies the umask and default ACLs.
int CreateTemporary(const std::string& directory, std::string* name) {
  for (int attempt = 0; attempt < 100; ++attempt) {
    *name = RandomName(directory);
    const int fd =
        ::open(name->c_str(), O_WRONLY | O_CREAT | O_EXCL | O_NOFOLLOW | O_CLOEXEC, 0666);
    if (fd >= 0 || errno != EEXIST) return fd;
  }
  errno = EEXIST;
  return -1;
}

// A second hard link to `target` beside it, so a rename undone can put the old file back; empty
// where the file system or the kernel's link protections refuse one.
std::string LinkBackup(const std::string& target) {
  for (int attempt = 0; attempt < 100; ++attempt) {
    const std::string name = RandomName(DirectoryOf(target));
    if (::link(target.c_str(), name.c_str()) == 0) return name;
    if (errno != EEXIST) break;
  }
  return "";
}

void SyncDirectory(const std::string& directory) {
  // Best effort: some file systems do not allow opening a directory.
  const int fd = ::open(directory.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (fd >= 0) {
    ::fsync(fd);
    ::close(fd);
  }
}

}  // namespace

int StandardStreamDescriptor(const std::string& given) {
  // "/dev//stdout" and "/dev/./stdout" name it too.
  const std::string path = std::filesystem::path(given).lexically_normal().string();
  int fd = -1;
  if (path == "/dev/stdout") {
    fd = STDOUT_FILENO;
  } else if (path == "/dev/stderr") {
    fd = STDERR_FILENO;
  } else {
    for (const char* prefix : {"/dev/fd/", "/proc/self/fd/", "/proc/thread-self/fd/"}) {
      const std::string start(prefix);
      if (path.compare(0, start.size(), start) != 0 || path.size() == start.size() ||
          path.size() > start.size() + 9)
        continue;
      const std::string digits = path.substr(start.size());
      if (digits.find_first_not_of("0123456789") != std::string::npos) continue;
      fd = std::atoi(digits.c_str());
    }
  }
  return fd >= 0 && ::fcntl(fd, F_GETFD) != -1 ? fd : -1;
}

AtomicFileSet::~AtomicFileSet() { Discard(); }

void AtomicFileSet::Discard() {
  for (const Output& output : outputs_) {
    if (!output.temporary.empty()) std::remove(output.temporary.c_str());
  }
  outputs_.clear();
}

Status AtomicFileSet::Stage(const std::string& path, const std::string& content) {
  if (path.empty()) return Status::InvalidArgument("an output path is empty");
  Output output;
  output.path = path;
  output.target = path;
  output.descriptor = StandardStreamDescriptor(path);
  if (output.descriptor >= 0) {  // written to the descriptor at Commit, whatever it refers to
    const int flags = ::fcntl(output.descriptor, F_GETFL);
    if (flags == -1 || (flags & O_ACCMODE) == O_RDONLY)
      return Status::IoError(path + ": the descriptor is not open for writing");
    // Redirected to a file (`> out.tum`): that file is this output, so another output naming it
    // is the same file.
    output.identity = FileOfDescriptor(output.descriptor);
    for (const Output& other : outputs_) {
      if (!output.identity.empty() && other.identity == output.identity) {
        return Status::InvalidArgument(path + ": the same file as " + other.path);
      }
    }
    output.content = content;
    outputs_.push_back(std::move(output));
    return Status::Ok();
  }
  // What `path` names, looked up by the kernel (so a symbolic link is followed only where the
  // kernel's protections allow it, e.g. fs.protected_symlinks in sticky directories).
  struct stat info;
  {
    Descriptor named(::open(path.c_str(), O_PATH | O_CLOEXEC));
    if (named.fd >= 0) {
      if (::fstat(named.fd, &info) != 0) {
        const int error = errno;
        return Status::IoError(path + ": cannot inspect: " + ErrnoText(error));
      }
      output.existed = true;
      // Its path as the kernel resolves it: a link and its target are one output, two hard
      // links two (each name gets its own new file).
      output.identity = FileOfDescriptor(named.fd);
      if (S_ISDIR(info.st_mode)) return Status::IoError(path + ": is a directory");
      if (!S_ISREG(info.st_mode)) {  // a stream, written by Commit
        output.content = content;
        outputs_.push_back(std::move(output));
        return Status::Ok();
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
        output.target.assign(resolved, static_cast<size_t>(length));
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
  if (!output.existed) {  // a new file: its folder resolved, so "./x" and "x" are one file
    const size_t slash = output.target.rfind('/');
    output.identity =
        ResolvedDirectory(DirectoryOf(output.target)) + "/" +
        (slash == std::string::npos ? output.target : output.target.substr(slash + 1));
  }
  for (const Output& other : outputs_) {
    if ((!other.temporary.empty() || other.descriptor >= 0) && other.identity == output.identity) {
      return Status::InvalidArgument(path + ": staged twice (as " + other.path + ")");
    }
  }

  // A regular or new file: a temporary created exclusively beside the target, given the
  // replaced file's permission bits (not setuid/setgid) and, where allowed, its owner; synced.
  const std::string directory = DirectoryOf(output.target);
  const int fd = CreateTemporary(directory, &output.temporary);
  if (fd < 0) {
    const int error = errno;
    return Status::IoError(path + ": cannot create a temporary file in " + directory + ": " +
                           ErrnoText(error));
  }
  if (output.existed) {
    (void)::fchown(fd, info.st_uid, info.st_gid);  // root only; best effort
    (void)::fchmod(fd, info.st_mode & 01777);      // best effort (some file systems refuse)
  }
  // The data reaches the disk (fsync) before Commit's rename makes it visible under `path`.
  bool written = WriteAll(fd, content) && ::fsync(fd) == 0;
  int error = written ? 0 : errno;
  if (::close(fd) != 0 && written) {
    written = false;
    error = errno;
  }
  if (!written) {
    std::remove(output.temporary.c_str());
    return Status::IoError(path + ": write failed: " + ErrnoText(error));
  }
  outputs_.push_back(std::move(output));
  return Status::Ok();
}

Status AtomicFileSet::Commit() {
  // Streams first: once one fails, no file has been published.
  for (const Output& output : outputs_) {
    if (!output.temporary.empty()) continue;
    bool regular = false;
    Status status = output.descriptor >= 0
                        ? WriteToDescriptor(output.path, output.descriptor, output.content)
                        : WriteThrough(output.path, output.content, &regular);
    if (status.ok() && regular) status = Status::IoError(output.path + ": changed while staged");
    if (!status.ok()) {
      Discard();
      return status;
    }
  }
  // Then the renames; the first that fails undoes those before it. The last one renamed needs
  // no backup: nothing after it can fail.
  size_t last_file = outputs_.size();
  for (size_t i = 0; i < outputs_.size(); ++i) {
    if (!outputs_[i].temporary.empty()) last_file = i;
  }
  std::vector<std::string> backups(outputs_.size());
  std::vector<size_t> published;
  Status status;
  for (size_t i = 0; i < outputs_.size() && status.ok(); ++i) {
    Output& output = outputs_[i];
    if (output.temporary.empty()) continue;
    if (output.existed && i != last_file) backups[i] = LinkBackup(output.target);
    if (std::rename(output.temporary.c_str(), output.target.c_str()) != 0) {
      const int error = errno;
      status = Status::IoError(output.path + ": cannot rename " + output.temporary +
                               " into place: " + ErrnoText(error));
      break;
    }
    output.temporary.clear();
    published.push_back(i);
  }
  if (!status.ok()) {
    std::string kept;  // what could not be put back, for the message
    for (size_t i : published) {
      const Output& output = outputs_[i];
      if (!backups[i].empty()) {
        if (std::rename(backups[i].c_str(), output.target.c_str()) == 0) {
          backups[i].clear();
        } else {
          kept += "; " + output.path + " keeps the new content, its old one is in " + backups[i];
          backups[i].clear();  // left on disk
        }
      } else if (!output.existed) {
        std::remove(output.target.c_str());
      } else {
        kept += "; " + output.path + " keeps the new content (no hard link for its old one)";
      }
    }
    if (!kept.empty()) status = Status::IoError(status.message() + kept);
  }
  for (const std::string& backup : backups) {
    if (!backup.empty()) std::remove(backup.c_str());
  }
  // Each rename (or its undoing) is durable once its directory is synced: each directory once.
  std::vector<std::string> directories;
  for (size_t i : published) {
    std::string directory = DirectoryOf(outputs_[i].target);
    if (std::find(directories.begin(), directories.end(), directory) == directories.end()) {
      directories.push_back(std::move(directory));
    }
  }
  for (const std::string& directory : directories) SyncDirectory(directory);
  Discard();
  return status;
}

Status WriteFileAtomically(const std::string& path, const std::string& content) {
  AtomicFileSet set;
  CAIRN_RETURN_IF_ERROR(set.Stage(path, content));
  return set.Commit();
}

Status WriteOrStage(AtomicFileSet* outputs, const std::string& path, const std::string& content) {
  return outputs != nullptr ? outputs->Stage(path, content) : WriteFileAtomically(path, content);
}

}  // namespace cairn
