#ifndef CAIRN_CORE_ATOMIC_FILE_H_
#define CAIRN_CORE_ATOMIC_FILE_H_

#include <string>
#include <vector>

#include "cairn/core/status.h"

namespace cairn {

// Several outputs written all or none: Stage each (its content lands in a temporary beside it),
// then Commit once. Each output is written as WriteFileAtomically (below) says. Commit writes the
// devices, FIFOs and pipes first (a failure there leaves no new file), then renames the
// temporaries into place; a rename that fails undoes the earlier ones (a file the set created is
// removed, a replaced one gets its old content back through a hard link kept until the end,
// where the file system allows one). Data sent to a device or pipe cannot be taken back. An
// uncommitted set removes its temporaries when destroyed; a process killed by SIGKILL leaves
// them (`.cairn-` and 16 hex digits, beside the output).
class AtomicFileSet {
 public:
  AtomicFileSet() = default;
  ~AtomicFileSet();
  AtomicFileSet(const AtomicFileSet&) = delete;
  AtomicFileSet& operator=(const AtomicFileSet&) = delete;

  // Writes `content` to a synced temporary beside `path` (a regular or new file), or keeps it
  // for Commit (a device, FIFO or pipe). Fails as WriteFileAtomically does, and when `path`
  // names a file already staged; on failure nothing of this output remains.
  Status Stage(const std::string& path, const std::string& content);

  // Publishes every staged output, or none of the files (above). The set is empty afterwards.
  Status Commit();

 private:
  struct Output {
    std::string path;       // as given, for messages
    std::string target;     // the file replaced (a symbolic link's target)
    std::string identity;   // the same file however spelled (device:inode, or resolved path)
    std::string temporary;  // empty for a stream
    std::string content;    // a stream's, written at Commit
    int descriptor = -1;    // a standard stream's (/dev/stdout: 1), written through it
    bool existed = false;
  };
  void Discard();
  std::vector<Output> outputs_;
};

// Writes `content` to `path` through a temporary file in the target's directory that is renamed
// into place, so a crash or a full disk never leaves half a result under `path`. The file's data
// is synced to disk before the rename, and the directory after it. The temporary has a unique
// random name (`.cairn-` and 16 hex digits), is created exclusively (so never through a link
// planted beside the output) with mode 0666 under the umask and default ACLs, and, replacing a
// file, takes that file's permission bits (not setuid/setgid) and, as root, its owner, where the
// file system allows. `path` is looked up by the kernel: a symbolic link is followed where the
// kernel's protections allow (its target is replaced, the link stays; a dangling link is
// refused); a device, FIFO or pipe (/dev/null, a FIFO) is written through as a stream (a FIFO
// without a reader blocks, as for any writer); /dev/stdout, /dev/stderr, /dev/fd/N and
// /proc/self/fd/N are written to that open descriptor itself, whatever it is (a shell's
// `> log` keeps the tool's other output and `>> log` appends); a directory is refused. A replaced
// file is a new inode: hard links to the old one keep the old content. An AtomicFileSet of one
// output.
Status WriteFileAtomically(const std::string& path, const std::string& content);

// The open descriptor /dev/stdout, /dev/stderr, /dev/fd/N or /proc/self/fd/N names (1, 2, N), or
// -1 for any other path or a descriptor that is not open.
int StandardStreamDescriptor(const std::string& path);

// What every writer taking an optional set does: Stage into `outputs`, or without one (nullptr)
// WriteFileAtomically.
Status WriteOrStage(AtomicFileSet* outputs, const std::string& path, const std::string& content);

}  // namespace cairn

#endif  // CAIRN_CORE_ATOMIC_FILE_H_
