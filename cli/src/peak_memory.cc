#include "cairn/cli/peak_memory.h"

#include <sys/resource.h>

namespace cairn {
namespace cli {

double PeakRssMegabytes() {
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  return static_cast<double>(usage.ru_maxrss) / 1024.0;  // Linux reports KB
}

}  // namespace cli
}  // namespace cairn
