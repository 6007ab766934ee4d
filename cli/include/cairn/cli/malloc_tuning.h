#ifndef CAIRN_CLI_MALLOC_TUNING_H_
#define CAIRN_CLI_MALLOC_TUNING_H_

namespace cairn {
namespace cli {

// For executables (Start in startup.h does it): keeps memory that a solve frees in the process
// for its next allocations instead of returning it to the kernel at once. glibc's defaults map
// every block over 128 KiB with mmap and trim the heap above 128 KiB of free space, so each
// factorization's workspace, the normal equations and the parsers' buffers are faulted in anew
// every time; on this machine kind page faults were a third of a small graph's run (intel:
// 3,200 faults, CPU time -18% with these settings). Blocks over 64 MiB are still mapped, and at
// most 128 MiB of free heap is kept. The first ~64 MiB of heap (48 MiB grown at once plus the
// 16 MiB top pad) are also given transparent huge pages (madvise; where the kernel allows them;
// a heap trimmed after growing past 128 MiB loses them): a 4 KiB page fault costs a trap into this
// virtual machine's hypervisor, and a small graph's run took 2,200 of them (intel: CPU time
// -28%, parking-garage -34%, docs/benchmarks.md "Page faults"). Environment settings
// (GLIBC_TUNABLES) are not overridden when they name malloc's parameters.
void KeepFreedMemoryForReuse();

}  // namespace cli
}  // namespace cairn

#endif  // CAIRN_CLI_MALLOC_TUNING_H_
