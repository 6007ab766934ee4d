// graph_io front door: format names and extensions, missing files.
#include "cairn/core/graph_io.h"

#include "core_test_util.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "test_util.h"

namespace cairn {
namespace {

using ::testing::HasSubstr;

TEST(GraphIoTest, ParseGraphFormat) {
  testing::ExpectParses<GraphFormat>(
      ParseGraphFormat,
      {{"auto", GraphFormat::kAuto}, {"g2o", GraphFormat::kG2o}, {"toro", GraphFormat::kToro}});
  GraphFormat format;
  EXPECT_FALSE(ParseGraphFormat("G2O", &format).ok());
  EXPECT_FALSE(ParseGraphFormat("", &format).ok());
}

TEST(GraphIoTest, ResolveGraphFormatFromExtension) {
  testing::ExpectResolves<GraphFormat>(ResolveGraphFormat,
                                       {{"a/b.g2o", GraphFormat::kAuto, GraphFormat::kG2o},
                                        {"w10000.graph", GraphFormat::kAuto, GraphFormat::kToro},
                                        {"w10000.graph", GraphFormat::kG2o, GraphFormat::kG2o}});
  testing::ExpectCannotResolve<GraphFormat>(ResolveGraphFormat, "graph.txt", "graph.txt");
}

TEST(GraphIoTest, MissingFileIsNotFound) {
  testing::ScratchDir dir;
  PoseGraph graph(&testing::CoreTestRegistry());
  const std::string path = dir.File("nope.g2o");
  const Status status = ReadGraph(path, GraphFormat::kAuto, ReadOptions(), &graph, nullptr);
  EXPECT_EQ(status.code(), Status::Code::kNotFound);
  EXPECT_THAT(status.message(), HasSubstr(path));
}

TEST(GraphIoTest, StreamWithoutKnownExtensionNeedsAFormat) {
  PoseGraph graph(&testing::CoreTestRegistry());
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
