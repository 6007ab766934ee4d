#include "cairn/cli/failure.h"

#include <new>
#include <stdexcept>
#include <string>
#include <vector>

#include "gmock/gmock.h"
#include "gtest/gtest.h"

namespace cairn::cli {
namespace {

using ::testing::HasSubstr;

int ReturnsSeven(int, char**) { return 7; }
int ThrowsBadAlloc(int, char**) { throw std::bad_alloc(); }
int AsksForTooMuch(int, char**) {
  std::vector<double> huge;
  huge.reserve(huge.max_size() + 1);  // std::length_error
  return 0;
}

TEST(RunGuardedTest, PassesTheBodysExitCodeThrough) {
  EXPECT_EQ(RunGuarded(ReturnsSeven, 0, nullptr), 7);
}

TEST(RunGuardedTest, AllocationFailureIsTheFailureExitWithAMessage) {
  ::testing::internal::CaptureStderr();
  EXPECT_EQ(RunGuarded(ThrowsBadAlloc, 0, nullptr), kFailureExitCode);
  EXPECT_THAT(::testing::internal::GetCapturedStderr(),
              HasSubstr("out of memory (std::bad_alloc)"));
  ::testing::internal::CaptureStderr();
  EXPECT_EQ(RunGuarded(AsksForTooMuch, 0, nullptr), kFailureExitCode);
  EXPECT_THAT(::testing::internal::GetCapturedStderr(),
              HasSubstr("out of memory (std::length_error"));
}

}  // namespace
}  // namespace cairn::cli
