// KITTI trajectories: 12 numbers a line, the rows of [R t], poses in order; SE2 lifted to z = 0.
#include "cairn/toolkit/kitti_trajectory.h"

#include <Eigen/Geometry>
#include <cmath>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "builtin_test_util.h"
#include "cairn/core/pose_graph.h"
#include "gtest/gtest.h"
#include "test_util.h"

namespace cairn {
namespace {

using testing::BuiltinRegistry;
using testing::ScratchDir;

// The numbers of each line of the file WriteKitti writes for the poses of `graph`; none, and a
// failed test, when it does not write.
std::vector<std::vector<double>> KittiRowsOf(const PoseGraph& graph) {
  const ScratchDir dir;
  const std::string path = dir.File("poses.txt");
  const Status status = WriteKitti(path, TrajectoryFromGraph(graph));
  EXPECT_TRUE(status.ok()) << status.ToString();
  std::ifstream in(path);
  std::vector<std::vector<double>> rows;
  for (std::string line; status.ok() && std::getline(in, line);) {
    std::istringstream fields(line);
    rows.emplace_back();
    for (double value; fields >> value;) rows.back().push_back(value);
  }
  return rows;
}

TEST(KittiTrajectoryTest, RowsAreTheRotationAndTranslationInIdOrder) {
  PoseGraph graph(&BuiltinRegistry());
  const Eigen::Quaterniond q =
      Eigen::Quaterniond(Eigen::AngleAxisd(0.7, Eigen::Vector3d(1.0, -2.0, 0.5).normalized()));
  const double se3[7] = {4.0, 5.0, 6.0, q.x(), q.y(), q.z(), q.w()};
  const double se2[3] = {1.0, 2.0, 0.5};
  ASSERT_TRUE(graph.AddVertex(7, VertexKind::kSE3, se3).ok());
  ASSERT_TRUE(graph.AddVertex(3, VertexKind::kSE2, se2).ok());
  const std::vector<std::vector<double>> rows = KittiRowsOf(graph);
  ASSERT_EQ(rows.size(), 2u);
  const Eigen::Matrix3d yaw = Eigen::AngleAxisd(0.5, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  const Eigen::Matrix3d rotations[2] = {yaw, q.toRotationMatrix()};
  const Eigen::Vector3d translations[2] = {{1.0, 2.0, 0.0}, {4.0, 5.0, 6.0}};
  for (int k = 0; k < 2; ++k) {  // id 3 (SE2) first, then id 7
    ASSERT_EQ(rows[k].size(), 12u) << "line " << k + 1;
    for (int r = 0; r < 3; ++r) {
      for (int c = 0; c < 3; ++c) {
        EXPECT_NEAR(rows[k][4 * r + c], rotations[k](r, c), 1e-15) << k << ": R" << r << c;
      }
      EXPECT_EQ(rows[k][4 * r + 3], translations[k][r]) << k << ": t" << r;
    }
  }
}

TEST(KittiTrajectoryTest, AnEmptyTrajectoryIsRefusedAndNothingWritten) {
  const ScratchDir dir;
  const Status status = WriteKitti(dir.File("none.txt"), Trajectory());
  EXPECT_FALSE(status.ok());
  EXPECT_NE(status.message().find("none.txt"), std::string::npos) << status.message();
  EXPECT_TRUE(dir.List().empty());
}

// Ids beyond 2^53 give equal double timestamps; KITTI has none, so such a graph writes.
TEST(KittiTrajectoryTest, IdsBeyondExactDoublesWrite) {
  PoseGraph graph(&BuiltinRegistry());
  const double pose[3] = {0.0, 0.0, 0.0};
  const double next[3] = {1.0, 0.0, 0.0};
  ASSERT_TRUE(graph.AddVertex(4611686018427387911, VertexKind::kSE2, pose).ok());
  ASSERT_TRUE(graph.AddVertex(4611686018427387913, VertexKind::kSE2, next).ok());
  const std::vector<std::vector<double>> rows = KittiRowsOf(graph);
  ASSERT_EQ(rows.size(), 2u);
  EXPECT_EQ(rows[1][3], 1.0);
}

TEST(KittiTrajectoryTest, ANonFinitePoseIsRefusedAndNothingWritten) {
  Trajectory trajectory;
  trajectory.poses.resize(2);
  trajectory.poses[1].pose.t.x() = std::nan("");
  const ScratchDir dir;
  const Status status = WriteKitti(dir.File("nan.txt"), trajectory);
  EXPECT_NE(status.message().find("pose 1 is not finite"), std::string::npos) << status.message();
  EXPECT_TRUE(dir.List().empty());
}

}  // namespace
}  // namespace cairn
