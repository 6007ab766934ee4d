#ifndef CAIRN_CORE_SHARED_OBJECT_CHECK_H_
#define CAIRN_CORE_SHARED_OBJECT_CHECK_H_

#include <string>

#include "cairn/core/status.h"

namespace cairn {
namespace internal {

// Whether `path` is an ELF shared object this process can dlopen without the loader touching
// bytes the file does not have: a regular file, an ELF header of this machine's class, byte
// order and architecture, type ET_DYN, program headers inside the file and every PT_LOAD
// segment's file bytes inside it. A truncated or foreign file fails here with the reason instead
// of crashing the process in dlopen (SIGBUS on a mapped segment past the end of the file). It
// checks the file as it is now; a file changed between this check and dlopen is not covered.
Status CheckLoadableSharedObject(const std::string& path);

}  // namespace internal
}  // namespace cairn

#endif  // CAIRN_CORE_SHARED_OBJECT_CHECK_H_
