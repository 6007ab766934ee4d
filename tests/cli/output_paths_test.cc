// CheckDistinctOutputs: two output flags naming one file are refused, however the path is spelt.
#include "cairn/cli/output_paths.h"

#include <unistd.h>

#include <filesystem>
#include <fstream>

#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "test_util.h"

namespace cairn::cli {
namespace {

TEST(OutputPathsTest, RefusesTwoOutputsOnOneFile) {
  testing::ScratchDir dir;
  const std::string out = dir.File("out.g2o");
  EXPECT_TRUE(CheckDistinctOutputs({{"output", out}, {"summary_json", dir.File("s.json")}}).ok());
  EXPECT_TRUE(CheckDistinctOutputs({{"output", out}, {"summary_json", ""}, {"plot", ""}}).ok());
  const Status same = CheckDistinctOutputs({{"output", out}, {"summary_json", out}});
  EXPECT_EQ(same.code(), Status::Code::kInvalidArgument);
  EXPECT_THAT(same.message(), ::testing::HasSubstr("--output and --summary_json"));
  // Spelt differently: `.` and `..`, and a symbolic link to it.
  EXPECT_FALSE(
      CheckDistinctOutputs({{"output", out}, {"plot", dir.path() + "/./x/../out.g2o"}}).ok());
  { std::ofstream(out) << "x"; }  // links are resolved where they lead to a file
  ASSERT_EQ(::symlink(out.c_str(), dir.File("link.g2o").c_str()), 0);
  EXPECT_FALSE(CheckDistinctOutputs({{"output", out}, {"plot", dir.File("link.g2o")}}).ok());
  // A dangling link is refused: it would resolve only once another output created its target.
  ASSERT_EQ(::symlink(dir.File("later.g2o").c_str(), dir.File("ahead.g2o").c_str()), 0);
  EXPECT_FALSE(
      CheckDistinctOutputs({{"output", dir.File("later.g2o")}, {"plot", dir.File("ahead.g2o")}})
          .ok());
  // Discarding several outputs is fine.
  EXPECT_TRUE(CheckDistinctOutputs({{"output", "/dev/null"}, {"summary_json", "/dev/null"}}).ok());
}

}  // namespace
}  // namespace cairn::cli
