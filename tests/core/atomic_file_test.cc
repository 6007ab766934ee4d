// WriteFileAtomically: content lands under the path, no temporary file is left behind, links
// and special files are handled as the header says, the mode is kept.
#include "cairn/core/atomic_file.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <fstream>
#include <sstream>
#include <string>

#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "test_util.h"

namespace cairn {
namespace {

TEST(AtomicFileTest, WritesAndReplacesWithoutLeavingTemporaries) {
  testing::ScratchDir dir;
  const std::string path = dir.File("out.txt");
  ASSERT_TRUE(WriteFileAtomically(path, "first\n").ok());
  EXPECT_EQ(testing::ReadFileText(path), "first\n");
  ASSERT_TRUE(WriteFileAtomically(path, "second, longer content\n").ok());
  EXPECT_EQ(testing::ReadFileText(path), "second, longer content\n");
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

mode_t ModeOf(const std::string& path) {
  struct stat info;
  EXPECT_EQ(::stat(path.c_str(), &info), 0) << path;
  return info.st_mode;
}

// Writes `path`, gives it `mode` and writes it again (call in ASSERT_NO_FATAL_FAILURE).
void ReplaceAFileOfMode(const std::string& path, mode_t mode) {
  ASSERT_TRUE(WriteFileAtomically(path, "first\n").ok());
  ASSERT_EQ(::chmod(path.c_str(), mode), 0);
  ASSERT_TRUE(WriteFileAtomically(path, "second\n").ok());
}

TEST(AtomicFileTest, KeepsTheModeOfTheFileItReplaces) {
  testing::ScratchDir dir;
  const std::string path = dir.File("secret.txt");
  ASSERT_NO_FATAL_FAILURE(ReplaceAFileOfMode(path, 0600));
  EXPECT_EQ(ModeOf(path) & 07777, 0600u);
  // A new file: 0666 less the umask.
  const mode_t mask = ::umask(027);
  ASSERT_TRUE(WriteFileAtomically(dir.File("new.txt"), "x").ok());
  ::umask(mask);
  EXPECT_EQ(ModeOf(dir.File("new.txt")) & 07777, 0640u);
}

TEST(AtomicFileTest, FollowsALinkGivenAsTheOutputAndKeepsIt) {
  testing::ScratchDir dir;
  const std::string target = dir.File("target.txt");
  ASSERT_TRUE(WriteFileAtomically(target, "old\n").ok());
  ASSERT_EQ(::symlink(target.c_str(), dir.File("link.txt").c_str()), 0);
  ASSERT_TRUE(WriteFileAtomically(dir.File("link.txt"), "new\n").ok());
  struct stat info;
  ASSERT_EQ(::lstat(dir.File("link.txt").c_str(), &info), 0);
  EXPECT_TRUE(S_ISLNK(info.st_mode));
  EXPECT_EQ(testing::ReadFileText(target), "new\n");
  EXPECT_THAT(dir.List(), ::testing::ElementsAre("link.txt", "target.txt"));
  // A dangling link is refused, naming it, and nothing is created.
  ASSERT_EQ(::symlink(dir.File("nowhere/x").c_str(), dir.File("dangling").c_str()), 0);
  const Status status = WriteFileAtomically(dir.File("dangling"), "x");
  EXPECT_EQ(status.code(), Status::Code::kIoError);
  EXPECT_THAT(status.message(), ::testing::HasSubstr("dangling"));
  EXPECT_THAT(dir.List(), ::testing::ElementsAre("dangling", "link.txt", "target.txt"));
}

TEST(AtomicFileTest, DropsSetuidAndWritesThroughAPipe) {
  testing::ScratchDir dir;
  const std::string path = dir.File("tool");
  ASSERT_NO_FATAL_FAILURE(ReplaceAFileOfMode(path, 04755));
  EXPECT_EQ(ModeOf(path) & 07777, 0755u);  // new content does not inherit setuid
  // A pipe named through /proc/self/fd (what /dev/stdout is when piped).
  int ends[2];
  ASSERT_EQ(::pipe(ends), 0);
  const Status status = WriteFileAtomically("/proc/self/fd/" + std::to_string(ends[1]), "piped\n");
  ::close(ends[1]);
  char buffer[64] = {};
  const ssize_t got = ::read(ends[0], buffer, sizeof(buffer) - 1);
  ::close(ends[0]);
  ASSERT_TRUE(status.ok()) << status.ToString();
  EXPECT_EQ(std::string(buffer, got > 0 ? got : 0), "piped\n");
}

// The temporary's name does not derive from the output's: a link planted at the old
// `<out>.tmp.<pid>` name is left alone, and a 254-byte file name works.
TEST(AtomicFileTest, ThePlantedTemporaryNameAndLongNamesDoNotMatter) {
  testing::ScratchDir dir;
  const std::string victim = dir.File("victim.txt");
  ASSERT_TRUE(WriteFileAtomically(victim, "keep\n").ok());
  const std::string out = dir.File("out.g2o");
  const std::string planted = out + ".tmp." + std::to_string(::getpid());
  ASSERT_EQ(::symlink(victim.c_str(), planted.c_str()), 0);
  ASSERT_TRUE(WriteFileAtomically(out, "result\n").ok());
  EXPECT_EQ(testing::ReadFileText(victim), "keep\n");
  EXPECT_EQ(testing::ReadFileText(out), "result\n");
  const std::string long_name = dir.File(std::string(254, 'n'));
  ASSERT_TRUE(WriteFileAtomically(long_name, "long\n").ok());
  EXPECT_EQ(testing::ReadFileText(long_name), "long\n");
}

TEST(AtomicFileTest, WritesThroughAFifoAndRefusesADirectory) {
  testing::ScratchDir dir;
  const std::string fifo = dir.File("pipe");
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  // A reader already there (non-blocking, so a regression fails instead of hanging): the short
  // write fits the pipe's buffer.
  const int reader = ::open(fifo.c_str(), O_RDONLY | O_NONBLOCK);
  ASSERT_GE(reader, 0);
  const Status status = WriteFileAtomically(fifo, "through\n");
  char buffer[64] = {};
  const ssize_t got = ::read(reader, buffer, sizeof(buffer) - 1);
  ::close(reader);
  ASSERT_TRUE(status.ok()) << status.ToString();
  EXPECT_EQ(std::string(buffer, got > 0 ? got : 0), "through\n");
  EXPECT_TRUE(S_ISFIFO(ModeOf(fifo)));  // still the FIFO, not a regular file
  EXPECT_EQ(WriteFileAtomically(dir.path(), "x").code(), Status::Code::kIoError);
  EXPECT_EQ(WriteFileAtomically("", "x").code(), Status::Code::kInvalidArgument);
  EXPECT_THAT(dir.List(), ::testing::ElementsAre("pipe"));
}

}  // namespace
}  // namespace cairn
