#ifndef CAIRN_CORE_ATOMIC_FILE_H_
#define CAIRN_CORE_ATOMIC_FILE_H_

#include <string>

#include "cairn/core/status.h"

namespace cairn {

// Writes `content` to `path` through a temporary file in the same directory that is renamed
// into place, so a crash or a full disk never leaves half a result under `path`. The file's data
// is synced to disk before the rename, and the directory after it. The temporary has a unique
// short name (`.cairn-XXXXXX`, mkstemp: created exclusively, so never through a link planted
// beside the output) and the mode and owner of the file it replaces (a new file: 0666 less the
// umask). A symbolic link given as `path` is followed (its target is replaced, the link stays);
// a device, FIFO or socket (e.g. /dev/null) is written through; a directory is refused. A
// replaced file is a new inode: hard links to the old one keep the old content.
Status WriteFileAtomically(const std::string& path, const std::string& content);

}  // namespace cairn

#endif  // CAIRN_CORE_ATOMIC_FILE_H_
