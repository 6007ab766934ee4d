#include "cairn/cli/datasets.h"

#include <fstream>
#include <string>
#include <vector>

#include "builtin_test_util.h"
#include "gtest/gtest.h"

namespace cairn::cli {
namespace {

using ::cairn::testing::BuiltinRegistry;
using ::cairn::testing::ScratchDir;

constexpr char kTwoPoses[] =
    "VERTEX_SE2 0 0 0 0\nVERTEX_SE2 1 1 0 0\nEDGE_SE2 0 1 1 0 0 1 0 0 1 0 1\n";

void Write(const std::string& path, const std::string& text) { std::ofstream(path) << text; }

// A data directory: intel.g2o, a.g2o and a.graph (sharing a base name), notes.txt.
class DatasetsTest : public ::testing::Test {
 protected:
  void SetUp() override {
    for (const char* name : {"intel.g2o", "a.g2o", "a.graph"}) Write(dir_.File(name), kTwoPoses);
    Write(dir_.File("notes.txt"), "not a graph");
  }
  std::vector<std::string> Names(const std::vector<DatasetFile>& files) {
    std::vector<std::string> names;
    for (const DatasetFile& file : files) names.push_back(file.name);
    return names;
  }
  ScratchDir dir_;
};

TEST_F(DatasetsTest, ListsEveryGraphFileSortedWhenNoNamesAreGiven) {
  std::vector<DatasetFile> files;
  ASSERT_TRUE(FindDatasets(dir_.path(), "", &files).ok());
  EXPECT_EQ(Names(files), (std::vector<std::string>{"a.g2o", "a.graph", "intel"}));
  EXPECT_EQ(files[2].path, dir_.File("intel.g2o"));
}

TEST_F(DatasetsTest, ListsTheNamedOnesInOrderOnceWithMissingOnesEmpty) {
  std::vector<DatasetFile> files;
  ASSERT_TRUE(FindDatasets(dir_.path(), "intel, moon,intel,a.graph", &files).ok());
  EXPECT_EQ(Names(files), (std::vector<std::string>{"intel", "moon", "a.graph"}));
  EXPECT_TRUE(files[1].path.empty());
}

TEST_F(DatasetsTest, FailsOnADirectoryThatIsNot) {
  std::vector<DatasetFile> files;
  EXPECT_EQ(FindDatasets(dir_.File("notes.txt"), "", &files).code(), Status::Code::kNotFound);
}

TEST_F(DatasetsTest, ForEachDatasetHandsEachReadGraphToRun) {
  std::vector<std::string> seen;
  const Status status =
      ForEachDataset(dir_.path(), "intel,a.g2o", BuiltinRegistry(),
                     [&](const DatasetFile& file, const PoseGraph& graph) {
                       seen.push_back(file.name + ":" + std::to_string(graph.vertices().size()));
                       return Status::Ok();
                     });
  ASSERT_TRUE(status.ok()) << status.ToString();
  EXPECT_EQ(seen, (std::vector<std::string>{"intel:2", "a.g2o:2"}));
}

TEST_F(DatasetsTest, ForEachDatasetStopsAtAMissingNameOrAFailedRun) {
  int runs = 0;
  const auto run = [&](const DatasetFile&, const PoseGraph&) {
    ++runs;
    return Status::Internal("diverged");
  };
  Status status = ForEachDataset(dir_.path(), "moon,intel", BuiltinRegistry(), run);
  EXPECT_EQ(status.message(), "moon: no such dataset in " + dir_.path());
  EXPECT_EQ(runs, 0);
  status = ForEachDataset(dir_.path(), "intel,a.g2o", BuiltinRegistry(), run);
  EXPECT_EQ(status.message(), "intel: diverged");
  EXPECT_EQ(runs, 1);
}

TEST_F(DatasetsTest, ForEachDatasetNamesAFileThatDoesNotRead) {
  Write(dir_.File("broken.g2o"), "VERTEX_SE2 0 0 0\n");
  const Status status =
      ForEachDataset(dir_.path(), "broken", BuiltinRegistry(),
                     [](const DatasetFile&, const PoseGraph&) { return Status::Ok(); });
  EXPECT_FALSE(status.ok());
  EXPECT_EQ(status.message().rfind("broken: ", 0), 0u) << status.message();
}

}  // namespace
}  // namespace cairn::cli
