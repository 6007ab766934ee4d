// CheckDistinctOutputs: two output flags naming one file are refused, however the path is spelt;
// CheckOutputFolders: an output into a folder that cannot take it is refused before any work.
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

// Relative spellings of a file not there yet ("o.g2o", "./o.g2o"): weakly_canonical kept the
// first relative and made the second absolute, so both were accepted and one output was lost.
TEST(OutputPathsTest, RefusesRelativeSpellingsOfOneNewFile) {
  testing::ScratchDir dir;
  const std::filesystem::path before = std::filesystem::current_path();
  std::filesystem::current_path(dir.path());
  const Status same = CheckDistinctOutputs({{"output", "o.g2o"}, {"summary_json", "./o.g2o"}});
  const Status other = CheckDistinctOutputs({{"output", "o.g2o"}, {"summary_json", "./s.json"}});
  std::filesystem::current_path(before);
  EXPECT_EQ(same.code(), Status::Code::kInvalidArgument) << same.ToString();
  EXPECT_TRUE(other.ok()) << other.ToString();
  // Standard streams are streams whatever they are redirected to.
  EXPECT_TRUE(
      CheckDistinctOutputs({{"output", "/dev/stdout"}, {"summary_json", "/dev/stdout"}}).ok());
}

// Issue: --summary_json into a missing folder failed after --output had been written.
TEST(OutputPathsTest, RefusesOutputsWhoseFolderIsMissingOrReadOnly) {
  const testing::ScratchDir dir;
  EXPECT_TRUE(CheckOutputFolders({{"output", dir.File("out.g2o")}, {"plot", "relative.svg"}}).ok());
  const Status missing = CheckOutputFolders(
      {{"output", dir.File("out.g2o")}, {"summary_json", dir.File("no/s.json")}});
  EXPECT_THAT(missing.message(),
              ::testing::HasSubstr("--summary_json=" + dir.File("no/s.json") + ": folder " +
                                   dir.File("no") + " does not exist"));
  { std::ofstream(dir.File("file")) << "x"; }
  EXPECT_FALSE(CheckOutputFolders({{"plot", dir.File("file/p.svg")}}).ok());  // not a folder
  EXPECT_TRUE(CheckOutputFolders({{"output", "/dev/null"}}).ok());  // a device: written through
  EXPECT_TRUE(CheckOutputFolders({{"output", ""}}).ok());           // not asked for
  if (::geteuid() != 0) {  // root writes into read-only folders
    std::filesystem::create_directory(dir.File("ro"));
    std::filesystem::permissions(
        dir.File("ro"), std::filesystem::perms::owner_read | std::filesystem::perms::owner_exec);
    EXPECT_THAT(CheckOutputFolders({{"output", dir.File("ro/o.g2o")}}).message(),
                ::testing::HasSubstr("is not writable"));
    std::filesystem::permissions(dir.File("ro"), std::filesystem::perms::owner_all);
  }
  EXPECT_FALSE(CheckOutputs({{"output", dir.File("no/o.g2o")}}).ok());
}

// Issue: cairn_plot --output equal to --input destroyed the input after reading it.
TEST(OutputPathsTest, RefusesAnOutputThatIsAnInput) {
  const testing::ScratchDir dir;
  const std::string map = dir.File("map.g2o");
  { std::ofstream(map) << "VERTEX_SE2 0 0 0 0\n"; }
  EXPECT_THAT(
      CheckOutputsAreNotInputs({{"output", dir.path() + "/./map.g2o"}}, {{"input", map}}).message(),
      ::testing::HasSubstr("--output and --input name the same file"));
  ASSERT_EQ(::symlink(map.c_str(), dir.File("link.g2o").c_str()), 0);
  EXPECT_FALSE(CheckOutputsAreNotInputs({{"json", dir.File("link.g2o")}}, {{"input", map}}).ok());
  EXPECT_TRUE(CheckOutputsAreNotInputs({{"output", dir.File("out.svg")}}, {{"input", map}}).ok());
  EXPECT_TRUE(CheckOutputsAreNotInputs({{"output", ""}}, {{"input", map}}).ok());
  EXPECT_TRUE(CheckOutputsAreNotInputs({{"output", "/dev/null"}}, {{"input", "/dev/null"}}).ok());
}

}  // namespace
}  // namespace cairn::cli
