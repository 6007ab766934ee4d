#include "cairn/cli/malloc_tuning.h"

#include <cstdlib>
#include <fstream>
#include <string>

#include <gtest/gtest.h>

namespace cairn::cli {
namespace {

// The VmFlags of the [heap] mapping that has "hg" (MADV_HUGEPAGE), or "" when none has.
std::string HugePageHeapFlags() {
  std::ifstream smaps("/proc/self/smaps");
  std::string line;
  bool in_heap = false;
  while (std::getline(smaps, line)) {
    if (line.find(" [heap]") != std::string::npos)
      in_heap = true;
    else if (line.rfind("VmFlags:", 0) == 0) {
      if (in_heap && line.find(" hg") != std::string::npos) return line;
      in_heap = false;
    }
  }
  return "";
}

TEST(MallocTuningTest, HeapGetsHugePagesAndStaysUsable) {
#if defined(__SANITIZE_ADDRESS__)
  GTEST_SKIP() << "the sanitizer's allocator does not grow the heap with brk";
#else
  if (std::getenv("GLIBC_TUNABLES") != nullptr) GTEST_SKIP() << "GLIBC_TUNABLES is set";
  if (!std::ifstream("/sys/kernel/mm/transparent_hugepage/enabled")) {
    GTEST_SKIP() << "the kernel has no transparent huge pages";
  }
  if (!HugePageHeapFlags().empty()) GTEST_SKIP() << "this process's heap is marked already";
  KeepFreedMemoryForReuse();
  EXPECT_NE(HugePageHeapFlags(), "") << "no [heap] mapping marked for transparent huge pages";
  // Allocating and freeing inside the marked part keeps it (the heap is not trimmed below it).
  char* block = static_cast<char*>(std::malloc(32 << 20));
  ASSERT_NE(block, nullptr);
  for (int i = 0; i < (32 << 20); i += 4096) block[i] = 1;
  std::free(block);
  EXPECT_NE(HugePageHeapFlags(), "") << "the marked heap was released by a free";
#endif
}

}  // namespace
}  // namespace cairn::cli
