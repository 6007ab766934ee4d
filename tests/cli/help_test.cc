// --help and --version: the program's own flags only, no source paths, the version.
#include "cairn/cli/help.h"

#include <string>

#include <gflags/gflags.h>

#include "cairn/version.h"
#include "gtest/gtest.h"

DEFINE_int32(help_test_flag, 7, "a flag the test program defines");

namespace cairn {
namespace cli {
namespace {

bool Lists(const std::vector<gflags::CommandLineFlagInfo>& flags, const std::string& name) {
  for (const gflags::CommandLineFlagInfo& flag : flags) {
    if (flag.name == name) return true;
  }
  return false;
}

TEST(HelpTest, OwnFlagsAreTheProgramsNotGlogsOrGflags) {
  const std::vector<gflags::CommandLineFlagInfo> flags = OwnFlags();
  EXPECT_TRUE(Lists(flags, "help_test_flag"));
  EXPECT_FALSE(Lists(flags, "logtostderr"));  // glog's
  EXPECT_FALSE(Lists(flags, "v"));
  EXPECT_FALSE(Lists(flags, "flagfile"));  // gflags'
  EXPECT_FALSE(Lists(flags, "help"));
}

TEST(HelpTest, HelpTextHasTheUsageAndFlagsWithoutFileNames) {
  const std::string text = HelpText("prog", "does things: prog --x=1");
  EXPECT_EQ(text.rfind("prog: does things: prog --x=1\n", 0), 0u) << text;
  EXPECT_NE(text.find("-help_test_flag (a flag the test program defines)"), std::string::npos)
      << text;
  EXPECT_NE(text.find("-helpfull"), std::string::npos);
  EXPECT_NE(text.find("-version"), std::string::npos);
  EXPECT_EQ(text.find("help_test.cc"), std::string::npos) << text;
  EXPECT_EQ(text.find("logtostderr"), std::string::npos) << text;
}

TEST(HelpTest, VersionText) {
  EXPECT_EQ(VersionText("cairn_x"), std::string("cairn_x ") + CAIRN_VERSION + "\n");
}

}  // namespace
}  // namespace cli
}  // namespace cairn
