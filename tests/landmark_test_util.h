// The committed landmark graphs (tests/graphs/landmarks_se{2,3}.g2o, the 3D one written by
// tests/graphs/make_landmarks_se3.cc) as test parameters, shared by their reading and writing
// tests (tests/factors/landmark_test.cc) and their solving tests
// (tests/solvers/builtin_factors_optimize_test.cc). Needs the built-in factors' tags only.
#ifndef CAIRN_TESTS_LANDMARK_TEST_UTIL_H_
#define CAIRN_TESTS_LANDMARK_TEST_UTIL_H_

#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "cairn/core/pose_graph.h"
#include "cairn/factors/point_observation.h"
#include "cairn/factors/point_variables.h"
#include "cairn/factors/pose_variables.h"
#include "gtest/gtest.h"
#include "test_util.h"

namespace cairn::testing {

// How many vertices and factors of `graph` have `tag`.
inline int CountTag(const PoseGraph& graph, const std::string& tag) {
  int count = 0;
  for (const Vertex& vertex : graph.vertices()) count += vertex.tag == tag;
  for (const Factor& factor : graph.factors()) count += factor.tag == tag;
  return count;
}

struct LandmarkFile {
  std::string name;
  int poses, points, odometry, observations;
  std::string pose_tag, point_tag, odometry_tag, observation_tag;
  // Landmark id -> true position (the file's header).
  std::vector<std::pair<VertexId, Eigen::Vector3d>> truth;
};

// landmarks_se2.g2o and landmarks_se3.g2o.
inline std::vector<LandmarkFile> LandmarkFiles() {
  return {LandmarkFile{"landmarks_se2.g2o",
                       12,
                       5,
                       12,
                       36,
                       kVertexSE2Tag,
                       kPointXYTag,
                       "EDGE_SE2",
                       kPointObservationSE2Tag,
                       {{100, {1.5, -1.5, 0}},
                        {101, {4.5, 1.5, 0}},
                        {102, {1.5, 4.5, 0}},
                        {103, {-1.5, 1.5, 0}},
                        {104, {1.5, 1.5, 0}}}},
          LandmarkFile{"landmarks_se3.g2o",
                       8,
                       5,
                       8,
                       26,
                       kVertexSE3Tag,
                       kPointXYZTag,
                       "EDGE_SE3:QUAT",
                       kPointObservationSE3Tag,
                       {{50, {0, 0, 1}},
                        {51, {4.5, 0, 0.5}},
                        {52, {0, 4.5, -0.5}},
                        {53, {-4.5, 0, 0.5}},
                        {54, {0, -4.5, 1.5}}}}};
}

// The parameter's name in test names: SE2 or SE3.
inline std::string LandmarkFileName(const ::testing::TestParamInfo<LandmarkFile>& info) {
  return info.param.pose_tag == kVertexSE2Tag ? std::string("SE2") : std::string("SE3");
}

// Reads `file` into `graph` (over the built-in registry) and expects its counts of poses, points,
// odometry and observations; false, with the test failed, when it does not read.
inline bool ReadLandmarkFile(const LandmarkFile& file, PoseGraph* graph) {
  const Status read =
      ReadGraph(TestGraphPath(file.name), GraphFormat::kAuto, ReadOptions(), graph, nullptr);
  EXPECT_TRUE(read.ok()) << read.ToString();
  if (!read.ok()) return false;
  EXPECT_EQ(CountTag(*graph, file.pose_tag), file.poses);
  EXPECT_EQ(CountTag(*graph, file.point_tag), file.points);
  EXPECT_EQ(CountTag(*graph, file.odometry_tag), file.odometry);
  EXPECT_EQ(CountTag(*graph, file.observation_tag), file.observations);
  return true;
}

// The EDGE_ lines of the committed test graph `file_name`: a file of factors only, whose
// vertices the reader makes and places by the spanning tree.
inline std::string EdgeLinesOf(const std::string& file_name) {
  std::istringstream lines(ReadFileText(TestGraphPath(file_name)));
  std::string line, edges;
  while (std::getline(lines, line)) {
    if (line.rfind("EDGE_", 0) == 0) edges += line + "\n";
  }
  return edges;
}

// A landmark (VERTEX_XY 0) with a lower id than the poses 1 and 2 it is observed from.
constexpr char kLandmarkWithTheLowestId[] =
    "VERTEX_XY 0 9 9\nVERTEX_SE2 1 0 0 0\nVERTEX_SE2 2 5 5 1\n"
    "EDGE_SE2 1 2 1 0 0.5 1 0 0 1 0 1\n"
    "EDGE_SE2_XY 2 0 1 1 1 0 1\n";

}  // namespace cairn::testing

#endif  // CAIRN_TESTS_LANDMARK_TEST_UTIL_H_
