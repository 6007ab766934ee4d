// WriteFileAtomically: content lands under the path, no temporary file is left behind.
#include "cairn/core/atomic_file.h"

#include <fstream>
#include <sstream>

#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "test_util.h"

namespace cairn {
namespace {

std::string ReadAll(const std::string& path) {
  std::ifstream in(path);
  std::ostringstream out;
  out << in.rdbuf();
  return out.str();
}

TEST(AtomicFileTest, WritesAndReplacesWithoutLeavingTemporaries) {
  testing::ScratchDir dir;
  const std::string path = dir.File("out.txt");
  ASSERT_TRUE(WriteFileAtomically(path, "first\n").ok());
  EXPECT_EQ(ReadAll(path), "first\n");
  ASSERT_TRUE(WriteFileAtomically(path, "second, longer content\n").ok());
  EXPECT_EQ(ReadAll(path), "second, longer content\n");
  EXPECT_THAT(dir.List(), ::testing::ElementsAre("out.txt"));
}

TEST(AtomicFileTest, FailsCleanlyInMissingDirectory) {
  testing::ScratchDir dir;
  const Status status = WriteFileAtomically(dir.File("missing/out.txt"), "x");
  EXPECT_FALSE(status.ok());
  EXPECT_EQ(status.code(), Status::Code::kIoError);
  EXPECT_THAT(status.message(), ::testing::HasSubstr("missing/out.txt"));
  EXPECT_TRUE(dir.List().empty());
}

}  // namespace
}  // namespace cairn
