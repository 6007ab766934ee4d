// graph_io front door: format names and extensions, missing files.
#include "cairn/core/graph_io.h"

#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "test_util.h"

namespace cairn {
namespace {

using ::testing::HasSubstr;

TEST(GraphIoTest, ParseGraphFormat) {
  GraphFormat format;
  ASSERT_TRUE(ParseGraphFormat("auto", &format).ok());
  EXPECT_EQ(format, GraphFormat::kAuto);
  ASSERT_TRUE(ParseGraphFormat("g2o", &format).ok());
  EXPECT_EQ(format, GraphFormat::kG2o);
  ASSERT_TRUE(ParseGraphFormat("toro", &format).ok());
  EXPECT_EQ(format, GraphFormat::kToro);
  EXPECT_FALSE(ParseGraphFormat("G2O", &format).ok());
  EXPECT_FALSE(ParseGraphFormat("", &format).ok());
}

TEST(GraphIoTest, ResolveGraphFormatFromExtension) {
  GraphFormat format;
  ASSERT_TRUE(ResolveGraphFormat("a/b.g2o", GraphFormat::kAuto, &format).ok());
  EXPECT_EQ(format, GraphFormat::kG2o);
  ASSERT_TRUE(ResolveGraphFormat("w10000.graph", GraphFormat::kAuto, &format).ok());
  EXPECT_EQ(format, GraphFormat::kToro);
  ASSERT_TRUE(ResolveGraphFormat("w10000.graph", GraphFormat::kG2o, &format).ok());
  EXPECT_EQ(format, GraphFormat::kG2o);
  const Status status = ResolveGraphFormat("graph.txt", GraphFormat::kAuto, &format);
  EXPECT_FALSE(status.ok());
  EXPECT_THAT(status.message(), HasSubstr("graph.txt"));
}

TEST(GraphIoTest, MissingFileIsNotFound) {
  testing::ScratchDir dir;
  PoseGraph graph(&testing::BuiltinRegistry());
  const std::string path = dir.File("nope.g2o");
  const Status status = ReadGraph(path, GraphFormat::kAuto, ReadOptions(), &graph, nullptr);
  EXPECT_EQ(status.code(), Status::Code::kNotFound);
  EXPECT_THAT(status.message(), HasSubstr(path));
}

TEST(GraphIoTest, StreamWithoutKnownExtensionNeedsAFormat) {
  PoseGraph graph(&testing::BuiltinRegistry());
  ReadReport report;
  EXPECT_FALSE(testing::ReadText("VERTEX_SE2 0 0 0 0\n", &graph, &report, ReadOptions(),
                                 GraphFormat::kAuto, "stdin")
                   .ok());
  EXPECT_TRUE(testing::ReadText("VERTEX_SE2 0 0 0 0\n", &graph, &report, ReadOptions(),
                                GraphFormat::kAuto, "stdin.g2o")
                  .ok());
  EXPECT_EQ(graph.vertices().size(), 1u);
}

}  // namespace
}  // namespace cairn
