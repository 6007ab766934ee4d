#include "cairn/cli/timers.h"

#include <time.h>

namespace cairn {
namespace cli {
namespace {

double ThreadCpuSeconds() {
  timespec now{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &now);
  return static_cast<double>(now.tv_sec) + 1e-9 * static_cast<double>(now.tv_nsec);
}

}  // namespace

double WallTimer::Seconds() const {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
}

void ThreadCpuTimer::Restart() { start_seconds_ = ThreadCpuSeconds(); }

double ThreadCpuTimer::Seconds() const { return ThreadCpuSeconds() - start_seconds_; }

}  // namespace cli
}  // namespace cairn
