// AtomicFileSet: several outputs published all or none; a failing stream or rename leaves no
// new file and no temporary, and a replaced file keeps its old content.
#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>

#include "cairn/core/atomic_file.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "test_util.h"

namespace cairn {
namespace {

TEST(AtomicFileSetTest, NothingIsVisibleBeforeCommit) {
  testing::ScratchDir dir;
  AtomicFileSet outputs;
  ASSERT_TRUE(outputs.Stage(dir.File("a.txt"), "a\n").ok());
  ASSERT_TRUE(outputs.Stage(dir.File("b.txt"), "b\n").ok());
  EXPECT_EQ(dir.List().size(), 2u);  // the two temporaries only
  EXPECT_FALSE(std::ifstream(dir.File("a.txt")).good());
  ASSERT_TRUE(outputs.Commit().ok());
  EXPECT_THAT(dir.List(), ::testing::ElementsAre("a.txt", "b.txt"));
  EXPECT_EQ(testing::ReadFileText(dir.File("b.txt")), "b\n");
}

TEST(AtomicFileSetTest, AnUncommittedSetLeavesNothing) {
  testing::ScratchDir dir;
  {
    AtomicFileSet outputs;
    ASSERT_TRUE(outputs.Stage(dir.File("a.txt"), "a\n").ok());
  }
  EXPECT_TRUE(dir.List().empty());
}

// /dev/full takes the open and refuses the write (ENOSPC): the files staged before it are not
// published.
TEST(AtomicFileSetTest, AFullDeviceLeavesNoNewFile) {
  testing::ScratchDir dir;
  ASSERT_TRUE(WriteFileAtomically(dir.File("old.txt"), "old\n").ok());
  AtomicFileSet outputs;
  ASSERT_TRUE(outputs.Stage(dir.File("new.txt"), "new\n").ok());
  ASSERT_TRUE(outputs.Stage(dir.File("old.txt"), "replaced\n").ok());
  ASSERT_TRUE(outputs.Stage("/dev/full", "x\n").ok());
  const Status status = outputs.Commit();
  EXPECT_EQ(status.code(), Status::Code::kIoError);
  EXPECT_THAT(status.message(), ::testing::HasSubstr("/dev/full"));
  EXPECT_THAT(dir.List(), ::testing::ElementsAre("old.txt"));
  EXPECT_EQ(testing::ReadFileText(dir.File("old.txt")), "old\n");
}

// A rename that fails (here: a directory appeared at the last output's path after staging, which
// no permission check stops, root included) undoes the earlier ones: the created file is
// removed, the replaced one holds its old content again, no temporary or backup is left.
TEST(AtomicFileSetTest, AFailedRenameUndoesTheEarlierOnes) {
  testing::ScratchDir dir;
  ASSERT_TRUE(WriteFileAtomically(dir.File("old.txt"), "old\n").ok());
  ASSERT_EQ(::chmod(dir.File("old.txt").c_str(), 0600), 0);
  AtomicFileSet outputs;
  ASSERT_TRUE(outputs.Stage(dir.File("old.txt"), "replaced\n").ok());
  ASSERT_TRUE(outputs.Stage(dir.File("new.txt"), "new\n").ok());
  ASSERT_TRUE(outputs.Stage(dir.File("last.txt"), "last\n").ok());
  ASSERT_EQ(::mkdir(dir.File("last.txt").c_str(), 0700), 0);
  ASSERT_TRUE(WriteFileAtomically(dir.File("last.txt/inside"), "x").ok());  // not empty
  const Status status = outputs.Commit();
  EXPECT_EQ(status.code(), Status::Code::kIoError);
  EXPECT_THAT(status.message(), ::testing::HasSubstr("last.txt: cannot rename"));
  EXPECT_THAT(dir.List(), ::testing::ElementsAre("last.txt", "old.txt"));
  EXPECT_EQ(testing::ReadFileText(dir.File("old.txt")), "old\n");
  struct stat info;
  ASSERT_EQ(::stat(dir.File("old.txt").c_str(), &info), 0);
  EXPECT_EQ(info.st_mode & 0777, 0600u);
}

// The same with the failure in the middle: the replaced file before it gets its old content
// back, the one after it (never renamed) keeps its own, and a stream staged last (written first)
// does not count as the last rename.
TEST(AtomicFileSetTest, AFailedRenameInTheMiddleLeavesTheLaterFilesAlone) {
  testing::ScratchDir dir;
  ASSERT_TRUE(WriteFileAtomically(dir.File("first.txt"), "first old\n").ok());
  ASSERT_TRUE(WriteFileAtomically(dir.File("last.txt"), "last old\n").ok());
  AtomicFileSet outputs;
  ASSERT_TRUE(outputs.Stage(dir.File("first.txt"), "first new\n").ok());
  ASSERT_TRUE(outputs.Stage(dir.File("middle.txt"), "middle\n").ok());
  ASSERT_TRUE(outputs.Stage(dir.File("last.txt"), "last new\n").ok());
  ASSERT_TRUE(outputs.Stage("/dev/null", "stream\n").ok());
  ASSERT_EQ(::mkdir(dir.File("middle.txt").c_str(), 0700), 0);
  ASSERT_TRUE(WriteFileAtomically(dir.File("middle.txt/inside"), "x").ok());  // not empty
  const Status status = outputs.Commit();
  EXPECT_EQ(status.code(), Status::Code::kIoError);
  EXPECT_THAT(status.message(), ::testing::HasSubstr("middle.txt: cannot rename"));
  EXPECT_THAT(dir.List(), ::testing::ElementsAre("first.txt", "last.txt", "middle.txt"));
  EXPECT_EQ(testing::ReadFileText(dir.File("first.txt")), "first old\n");
  EXPECT_EQ(testing::ReadFileText(dir.File("last.txt")), "last old\n");
}

TEST(AtomicFileSetTest, RefusesOneFileStagedTwice) {
  testing::ScratchDir dir;
  AtomicFileSet outputs;
  ASSERT_TRUE(outputs.Stage(dir.File("a.txt"), "a\n").ok());
  const Status status = outputs.Stage(dir.File("a.txt"), "again\n");
  EXPECT_EQ(status.code(), Status::Code::kInvalidArgument);
  ASSERT_TRUE(outputs.Commit().ok());
  EXPECT_THAT(dir.List(), ::testing::ElementsAre("a.txt"));
  EXPECT_EQ(testing::ReadFileText(dir.File("a.txt")), "a\n");
}

// One file under two spellings is one output: "x" and "./x" (new), a link and its target.
TEST(AtomicFileSetTest, RefusesOneFileStagedUnderTwoSpellings) {
  testing::ScratchDir dir;
  { std::ofstream(dir.File("e.txt")) << "old\n"; }
  ASSERT_EQ(::symlink(dir.File("e.txt").c_str(), dir.File("l.txt").c_str()), 0);
  ASSERT_EQ(::mkdir(dir.File("sub").c_str(), 0755), 0);
  AtomicFileSet outputs;
  ASSERT_TRUE(outputs.Stage(dir.File("n.txt"), "n\n").ok());
  EXPECT_EQ(outputs.Stage(dir.path() + "/./sub/../n.txt", "again\n").code(),
            Status::Code::kInvalidArgument);
  ASSERT_TRUE(outputs.Stage(dir.File("e.txt"), "e\n").ok());
  EXPECT_EQ(outputs.Stage(dir.File("l.txt"), "through the link\n").code(),
            Status::Code::kInvalidArgument);
  ASSERT_TRUE(outputs.Commit().ok());
  EXPECT_EQ(testing::ReadFileText(dir.File("n.txt")), "n\n");
  EXPECT_EQ(testing::ReadFileText(dir.File("e.txt")), "e\n");
}

// /dev/stdout redirected to a file (a shell's `>> log`) is written through descriptor 1: the
// file keeps what it had. Before, the path resolved to the file and the file was replaced.
TEST(AtomicFileSetTest, StandardOutputIsWrittenThroughItsDescriptor) {
  testing::ScratchDir dir;
  const std::string log = dir.File("log.txt");
  { std::ofstream(log) << "before\n"; }
  std::fflush(stdout);
  const int saved = ::dup(STDOUT_FILENO);
  const int appended = ::open(log.c_str(), O_WRONLY | O_APPEND);
  ASSERT_GE(saved, 0);
  ASSERT_GE(appended, 0);
  ::dup2(appended, STDOUT_FILENO);
  ::close(appended);
  const Status status = WriteFileAtomically("/dev/stdout", "written\n");
  ::dup2(saved, STDOUT_FILENO);
  ::close(saved);
  ASSERT_TRUE(status.ok()) << status.ToString();
  EXPECT_EQ(testing::ReadFileText(log), "before\nwritten\n");
  EXPECT_THAT(dir.List(), ::testing::ElementsAre("log.txt"));
  EXPECT_EQ(StandardStreamDescriptor("/dev/stdout"), STDOUT_FILENO);
  EXPECT_EQ(StandardStreamDescriptor("/dev/fd/2"), STDERR_FILENO);
  EXPECT_EQ(StandardStreamDescriptor("/proc/self/fd/1"), STDOUT_FILENO);
  EXPECT_EQ(StandardStreamDescriptor("/dev//stdout"), STDOUT_FILENO);
  EXPECT_EQ(StandardStreamDescriptor("/proc/thread-self/fd/1"), STDOUT_FILENO);
  EXPECT_EQ(StandardStreamDescriptor("/dev/fd/999999"), -1);  // not open
  EXPECT_EQ(StandardStreamDescriptor("/dev/fd/1x"), -1);
  EXPECT_EQ(StandardStreamDescriptor("/dev/stdoutx"), -1);
  EXPECT_EQ(StandardStreamDescriptor(log), -1);
}

// Standard output redirected to a file that another output names is one file (the rename would
// unlink what was written through the descriptor); a read-only descriptor is refused up front.
TEST(AtomicFileSetTest, RefusesARedirectedStreamNamedAgainAndAReadOnlyOne) {
  testing::ScratchDir dir;
  const std::string file = dir.File("r.tum");
  { std::ofstream(file) << ""; }
  const int writable = ::open(file.c_str(), O_WRONLY);
  const int readable = ::open(file.c_str(), O_RDONLY);
  ASSERT_GE(writable, 0);
  ASSERT_GE(readable, 0);
  {
    AtomicFileSet outputs;
    ASSERT_TRUE(outputs.Stage("/dev/fd/" + std::to_string(writable), "through\n").ok());
    EXPECT_EQ(outputs.Stage(file, "renamed\n").code(), Status::Code::kInvalidArgument);
  }
  {
    AtomicFileSet outputs;
    ASSERT_TRUE(outputs.Stage(file, "renamed\n").ok());
    EXPECT_EQ(outputs.Stage("/dev/fd/" + std::to_string(writable), "through\n").code(),
              Status::Code::kInvalidArgument);
  }
  AtomicFileSet outputs;
  EXPECT_EQ(outputs.Stage("/dev/fd/" + std::to_string(readable), "x\n").code(),
            Status::Code::kIoError);
  ::close(writable);
  ::close(readable);
}

// Two hard links are two outputs: each name gets its own new file.
TEST(AtomicFileSetTest, TwoHardLinksAreTwoOutputs) {
  testing::ScratchDir dir;
  { std::ofstream(dir.File("a.txt")) << "old\n"; }
  ASSERT_EQ(::link(dir.File("a.txt").c_str(), dir.File("b.txt").c_str()), 0);
  AtomicFileSet outputs;
  ASSERT_TRUE(outputs.Stage(dir.File("a.txt"), "a\n").ok());
  ASSERT_TRUE(outputs.Stage(dir.File("b.txt"), "b\n").ok());
  ASSERT_TRUE(outputs.Commit().ok());
  EXPECT_EQ(testing::ReadFileText(dir.File("a.txt")), "a\n");
  EXPECT_EQ(testing::ReadFileText(dir.File("b.txt")), "b\n");
}

}  // namespace
}  // namespace cairn
