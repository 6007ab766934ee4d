#ifndef CAIRN_CLI_TIMERS_H_
#define CAIRN_CLI_TIMERS_H_

#include <chrono>

namespace cairn {
namespace cli {

// Wall time (steady clock) since construction or the last Restart.
class WallTimer {
 public:
  WallTimer() { Restart(); }
  void Restart() { start_ = std::chrono::steady_clock::now(); }
  double Seconds() const;
  double Milliseconds() const { return 1e3 * Seconds(); }

 private:
  std::chrono::steady_clock::time_point start_;
};

// The calling thread's CPU time (CLOCK_THREAD_CPUTIME_ID) since construction or the last
// Restart: time the machine's other jobs preempt the thread does not count, so on a shared
// machine it is the steadier number.
class ThreadCpuTimer {
 public:
  ThreadCpuTimer() { Restart(); }
  void Restart();
  double Seconds() const;
  double Milliseconds() const { return 1e3 * Seconds(); }

 private:
  double start_seconds_ = 0.0;
};

}  // namespace cli
}  // namespace cairn

#endif  // CAIRN_CLI_TIMERS_H_
