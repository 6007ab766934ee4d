#include "cairn/cli/openmp_serial.h"

#include <omp.h>

#include <cstdlib>

namespace cairn {
namespace cli {

void MakeOpenMpSerialUnlessLimited() {
  if (std::getenv("OMP_THREAD_LIMIT") != nullptr) return;
  omp_set_max_active_levels(0);
}

}  // namespace cli
}  // namespace cairn
