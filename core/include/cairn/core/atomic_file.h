#ifndef CAIRN_CORE_ATOMIC_FILE_H_
#define CAIRN_CORE_ATOMIC_FILE_H_

#include <string>

#include "cairn/core/status.h"

namespace cairn {

// Writes `content` to `path` through a temporary file in the target's directory that is renamed
// into place, so a crash or a full disk never leaves half a result under `path`. The file's data
// is synced to disk before the rename, and the directory after it. The temporary has a unique
// random name (`.cairn-` and 16 hex digits), is created exclusively (so never through a link
// planted beside the output) with mode 0666 under the umask and default ACLs, and, replacing a
// file, takes that file's permission bits (not setuid/setgid) and, as root, its owner, where the
// file system allows. `path` is looked up by the kernel: a symbolic link is followed where the
// kernel's protections allow (its target is replaced, the link stays; a dangling link is
// refused); a device, FIFO or pipe (/dev/null, /dev/stdout) is written through as a stream (a
// FIFO without a reader blocks, as for any writer); a directory is refused. A replaced file is
// a new inode: hard links to the old one keep the old content.
Status WriteFileAtomically(const std::string& path, const std::string& content);

}  // namespace cairn

#endif  // CAIRN_CORE_ATOMIC_FILE_H_
