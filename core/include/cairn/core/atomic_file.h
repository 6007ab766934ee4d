#ifndef CAIRN_CORE_ATOMIC_FILE_H_
#define CAIRN_CORE_ATOMIC_FILE_H_

#include <string>

#include "cairn/core/status.h"

namespace cairn {

// Writes `content` to `path` through a temporary file in the same directory that is renamed
// into place, so a crash or a full disk never leaves half a result under `path`. The file's data
// is synced to disk before the rename, and the directory after it.
Status WriteFileAtomically(const std::string& path, const std::string& content);

}  // namespace cairn

#endif  // CAIRN_CORE_ATOMIC_FILE_H_
