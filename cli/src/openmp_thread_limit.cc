#include "cairn/cli/openmp_thread_limit.h"

#include <unistd.h>
#include <cstdlib>

namespace cairn {
namespace cli {

void ReexecWithOpenMpThreadLimit(char** argv) {
  if (std::getenv("OMP_THREAD_LIMIT") != nullptr) return;
  if (::setenv("OMP_THREAD_LIMIT", "1", /*overwrite=*/0) != 0) return;
  ::execv("/proc/self/exe", argv);
  // execv failed (no /proc?): carry on uncapped; OMP_THREAD_LIMIT stays set for children.
}

}  // namespace cli
}  // namespace cairn
