#include "cairn/cli/malloc_tuning.h"

#include <malloc.h>

#include <cstdlib>
#include <cstring>

namespace cairn {
namespace cli {

void KeepFreedMemoryForReuse() {
  const char* tunables = std::getenv("GLIBC_TUNABLES");
  if (tunables != nullptr && std::strstr(tunables, "glibc.malloc.") != nullptr) return;
  mallopt(M_MMAP_THRESHOLD, 64 << 20);
  mallopt(M_TRIM_THRESHOLD, 128 << 20);
  mallopt(M_TOP_PAD, 16 << 20);
}

}  // namespace cli
}  // namespace cairn
