#include "cairn/cli/malloc_tuning.h"

#include <malloc.h>
#include <sys/mman.h>
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <cstring>

namespace cairn {
namespace cli {
namespace {

constexpr std::uintptr_t kHugePageBytes = std::uintptr_t{2} << 20;  // x86-64's PMD page
// Below the mmap threshold (so it comes from the heap) and, with the top pad, below the trim
// threshold (so freeing it keeps it).
constexpr std::size_t kHugeHeapBytes = std::size_t{48} << 20;

// Grows the heap by `bytes` now and asks for transparent huge pages on the new part (what
// GLIBC_TUNABLES=glibc.malloc.hugetlb=1 does, which a running process cannot set). Nothing is
// touched: the memory becomes resident, 2 MiB at a time, when the solve uses it. Does nothing
// where malloc does not grow the heap with brk (a sanitizer's allocator, another libc).
void HugePagesForHeap(std::size_t bytes) {
  char* const before = static_cast<char*>(sbrk(0));
  void* block = std::malloc(bytes);
  if (block == nullptr) return;
  std::free(block);
  char* const after = static_cast<char*>(sbrk(0));
  if (before == reinterpret_cast<char*>(-1) ||
      after - before < static_cast<std::ptrdiff_t>(bytes)) {
    return;
  }
  const std::uintptr_t begin =
      (reinterpret_cast<std::uintptr_t>(before) + kHugePageBytes - 1) & ~(kHugePageBytes - 1);
  const std::uintptr_t end = reinterpret_cast<std::uintptr_t>(after) & ~(kHugePageBytes - 1);
  if (end > begin) madvise(reinterpret_cast<void*>(begin), end - begin, MADV_HUGEPAGE);
}

}  // namespace

void KeepFreedMemoryForReuse() {
  const char* tunables = std::getenv("GLIBC_TUNABLES");
  if (tunables != nullptr && std::strstr(tunables, "glibc.malloc.") != nullptr) return;
  mallopt(M_MMAP_THRESHOLD, 64 << 20);
  mallopt(M_TRIM_THRESHOLD, 128 << 20);
  mallopt(M_TOP_PAD, 16 << 20);
  HugePagesForHeap(kHugeHeapBytes);
}

}  // namespace cli
}  // namespace cairn
