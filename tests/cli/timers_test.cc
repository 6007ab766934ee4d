#include "cairn/cli/timers.h"

#include <chrono>
#include <thread>

#include "gtest/gtest.h"

namespace cairn::cli {
namespace {

TEST(TimersTest, WallTimerCountsSleepAndRestarts) {
  WallTimer timer;
  std::this_thread::sleep_for(std::chrono::milliseconds(100));
  const double seconds = timer.Seconds();
  EXPECT_GE(seconds, 0.1);
  EXPECT_GE(timer.Milliseconds(), 1e3 * seconds);
  timer.Restart();
  EXPECT_LT(timer.Seconds(), seconds);
}

TEST(TimersTest, ThreadCpuTimerCountsWorkNotSleep) {
  ThreadCpuTimer timer;
  std::this_thread::sleep_for(std::chrono::milliseconds(50));
  EXPECT_LT(timer.Seconds(), 0.04);  // sleeping takes no CPU
  volatile double sum = 0.0;
  const WallTimer wall;
  while (wall.Seconds() < 0.02) sum = sum + 1.0;
  EXPECT_GT(timer.Milliseconds(), 0.0);
  EXPECT_GE(timer.Seconds(), 0.0);
}

}  // namespace
}  // namespace cairn::cli
