// Trajectories: lifting a graph's vertices, format names, TUM and g2o-vertex reading (and every
// kind of bad input, named path:line), the bit-exact TUM round trip, and association by id and
// by timestamp (TUM associate.py's greedy nearest match within a tolerance).
#include "cairn/toolkit/trajectory.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <limits>
#include <random>
#include <sstream>
#include <string>
#include <tuple>
#include <utility>
#include <vector>

#include "builtin_test_util.h"
#include "cairn/core/factor_registry.h"
#include "cairn/core/graph_io.h"
#include "cairn/core/pose_graph.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"

namespace cairn {
namespace {

using testing::BuiltinRegistry;
using ::testing::HasSubstr;
using testing::ScratchDir;

void WriteText(const std::string& path, const std::string& text) {
  std::ofstream out(path);
  out << text;
}

std::string ReadText(const std::string& path) {
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

// The trajectory of `text` written to the file `name` (its extension gives the format) and read
// back; a file that does not read fails the test.
Trajectory TrajectoryOfText(const std::string& name, const std::string& text) {
  ScratchDir dir;
  const std::string path = dir.File(name);
  WriteText(path, text);
  Trajectory trajectory;
  const Status status = ReadTrajectory(path, TrajectoryFormat::kAuto, &trajectory);
  EXPECT_TRUE(status.ok()) << status.ToString();
  return trajectory;
}

StampedPose Stamped(double timestamp, VertexId id,
                    const Eigen::Vector3d& t = Eigen::Vector3d::Zero(),
                    const Eigen::Quaterniond& q = Eigen::Quaterniond::Identity()) {
  StampedPose stamped;
  stamped.timestamp = timestamp;
  stamped.id = id;
  stamped.pose = SE3(t, q);
  return stamped;
}

Trajectory WithStamps(const std::vector<double>& stamps) {
  Trajectory trajectory;
  for (size_t i = 0; i < stamps.size(); ++i) {
    trajectory.poses.push_back(Stamped(stamps[i], static_cast<VertexId>(i)));
  }
  return trajectory;
}

// A sentinel trajectory, to check that failing reads leave their output alone.
Trajectory Sentinel() { return WithStamps({42.0}); }

void ExpectSentinel(const Trajectory& trajectory) {
  ASSERT_EQ(trajectory.poses.size(), 1u);
  EXPECT_EQ(trajectory.poses[0].timestamp, 42.0);
}

TEST(TrajectoryTest, FromGraphSortsByIdAndLiftsSE2) {
  PoseGraph graph(&BuiltinRegistry());
  const double se2[3] = {1.0, 2.0, 0.5};
  const double se3[7] = {4.0, 5.0, 6.0, 0.0, 0.0, 0.6, 0.8};
  ASSERT_TRUE(graph.AddVertex(7, VertexKind::kSE3, se3).ok());
  ASSERT_TRUE(graph.AddVertex(3, VertexKind::kSE2, se2).ok());
  const Trajectory trajectory = TrajectoryFromGraph(graph);
  ASSERT_EQ(trajectory.poses.size(), 2u);
  EXPECT_EQ(trajectory.poses[0].id, 3);
  EXPECT_EQ(trajectory.poses[0].timestamp, 3.0);
  EXPECT_EQ(trajectory.poses[0].pose.t, Eigen::Vector3d(1.0, 2.0, 0.0));
  const Eigen::Quaterniond yaw(Eigen::AngleAxisd(0.5, Eigen::Vector3d::UnitZ()));
  EXPECT_NEAR(trajectory.poses[0].pose.q.angularDistance(yaw), 0.0, 1e-15);
  EXPECT_EQ(trajectory.poses[1].id, 7);
  EXPECT_EQ(trajectory.poses[1].timestamp, 7.0);
  EXPECT_EQ(trajectory.poses[1].pose.t, Eigen::Vector3d(4.0, 5.0, 6.0));
  EXPECT_EQ(trajectory.poses[1].pose.q.coeffs(), Eigen::Vector4d(0.0, 0.0, 0.6, 0.8));
  EXPECT_TRUE(CheckTrajectory(trajectory).ok());
}

// A landmark graph's trajectory is its poses: from the graph and from the file alike.
TEST(TrajectoryTest, ALandmarkGraphsTrajectoryIsItsPoses) {
  const std::string path = testing::TestGraphPath("landmarks_se2.g2o");
  PoseGraph graph(&BuiltinRegistry());
  ASSERT_TRUE(ReadGraph(path, GraphFormat::kAuto, ReadOptions(), &graph, nullptr).ok());
  ASSERT_EQ(graph.vertices().size(), 17u);
  const Trajectory from_graph = TrajectoryFromGraph(graph);
  ASSERT_EQ(from_graph.poses.size(), 12u);
  EXPECT_EQ(from_graph.poses.back().id, 11);
  Trajectory from_file;
  ASSERT_TRUE(ReadTrajectory(path, TrajectoryFormat::kG2o, &from_file).ok());
  ASSERT_EQ(from_file.poses.size(), 12u);
  for (size_t i = 0; i < 12; ++i) {
    EXPECT_EQ(from_file.poses[i].id, from_graph.poses[i].id);
    EXPECT_EQ(from_file.poses[i].pose.t, from_graph.poses[i].pose.t);
  }
  const ScratchDir scratch;
  WriteText(scratch.File("points.g2o"), "VERTEX_XY 0 1 2\nVERTEX_TRACKXYZ 1 1 2 3\n");
  Trajectory none;
  EXPECT_THAT(ReadTrajectory(scratch.File("points.g2o"), TrajectoryFormat::kG2o, &none).message(),
              HasSubstr("no VERTEX_SE2 or VERTEX_SE3:QUAT lines"));
}

TEST(TrajectoryTest, FormatNamesAndExtensions) {
  testing::ExpectParses<TrajectoryFormat>(ParseTrajectoryFormat,
                                          {{"tum", TrajectoryFormat::kTum},
                                           {"g2o", TrajectoryFormat::kG2o},
                                           {"auto", TrajectoryFormat::kAuto}});
  TrajectoryFormat format;
  EXPECT_THAT(ParseTrajectoryFormat("kitti", &format).message(), HasSubstr("'kitti'"));
  EXPECT_STREQ(TrajectoryFormatName(TrajectoryFormat::kTum), "tum");

  testing::ExpectResolves<TrajectoryFormat>(
      ResolveTrajectoryFormat,
      {{"a/b.g2o", TrajectoryFormat::kAuto, TrajectoryFormat::kG2o},
       {"b.tum", TrajectoryFormat::kAuto, TrajectoryFormat::kTum},
       {"groundtruth.txt", TrajectoryFormat::kAuto, TrajectoryFormat::kTum},
       {"b.csv", TrajectoryFormat::kG2o, TrajectoryFormat::kG2o}});
  testing::ExpectCannotResolve<TrajectoryFormat>(ResolveTrajectoryFormat, "b.csv",
                                                 "b.csv: cannot tell the trajectory format");
}

TEST(TrajectoryTest, ReadsTumWithCommentsBlankLinesAndNonUnitQuaternions) {
  const Trajectory trajectory =
      TrajectoryOfText("traj.tum",
                       "# timestamp tx ty tz qx qy qz qw\n"
                       "\n"
                       "1305031102.175304 1.3405 0.6266 1.6575 0.6574 0.6126 -0.2949 -0.3248\n"
                       "   # indented comment\n"
                       "1305031102.2\t1 2 3 0 0 0 2\r\n"
                       "1305031102.3 -1 -2 -3 0 0 0.6 0.8\n");
  ASSERT_EQ(trajectory.poses.size(), 3u);
  EXPECT_EQ(trajectory.poses[0].timestamp, 1305031102.175304);
  EXPECT_EQ(trajectory.poses[0].id, 0);
  EXPECT_EQ(trajectory.poses[0].pose.t, Eigen::Vector3d(1.3405, 0.6266, 1.6575));
  EXPECT_NEAR(trajectory.poses[0].pose.q.norm(), 1.0, 1e-15);
  EXPECT_EQ(trajectory.poses[1].id, 1);
  EXPECT_EQ(trajectory.poses[1].timestamp, 1305031102.2);
  EXPECT_EQ(trajectory.poses[1].pose.q.coeffs(), Eigen::Vector4d(0, 0, 0, 1));  // renormalized
  EXPECT_EQ(trajectory.poses[2].id, 2);
  EXPECT_EQ(trajectory.poses[2].pose.t, Eigen::Vector3d(-1, -2, -3));
  EXPECT_EQ(trajectory.poses[2].pose.q.coeffs(), Eigen::Vector4d(0, 0, 0.6, 0.8));
}

TEST(TrajectoryTest, TumRoundTripIsBitExact) {
  std::mt19937 rng(7);
  Trajectory trajectory;
  double stamp = 1305031102.175304;
  for (int i = 0; i < 50; ++i) {
    stamp += testing::Uniform(&rng, 1e-3, 0.1);
    const Eigen::Vector3d t(testing::Uniform(&rng, -1e3, 1e3), testing::Uniform(&rng, -1, 1),
                            testing::Uniform(&rng, -1e-7, 1e-7));
    trajectory.poses.push_back(Stamped(stamp, i, t, testing::RandomQuaternion(&rng)));
  }
  trajectory.poses.push_back(Stamped(stamp + 1.0, 50, Eigen::Vector3d(0.1, 1.0 / 3.0, -0.0)));
  ScratchDir dir;
  const std::string path = dir.File("out.tum");
  ASSERT_TRUE(WriteTum(path, trajectory).ok());
  Trajectory read;
  const Status status = ReadTrajectory(path, TrajectoryFormat::kAuto, &read);
  ASSERT_TRUE(status.ok()) << status.ToString();
  ASSERT_EQ(read.poses.size(), trajectory.poses.size());
  for (size_t i = 0; i < read.poses.size(); ++i) {
    EXPECT_EQ(read.poses[i].timestamp, trajectory.poses[i].timestamp) << i;
    EXPECT_EQ(read.poses[i].id, static_cast<VertexId>(i));
    EXPECT_EQ(read.poses[i].pose.t, trajectory.poses[i].pose.t) << i;
    EXPECT_EQ(read.poses[i].pose.q.coeffs(), trajectory.poses[i].pose.q.coeffs()) << i;
  }
  // The text itself: a header, then shortest round-tripping numbers; rewriting is identical.
  const std::string text = ReadText(path);
  EXPECT_EQ(text.rfind("# timestamp tx ty tz qx qy qz qw\n", 0), 0u);
  EXPECT_THAT(text, HasSubstr(" 0.1 0.3333333333333333 -0 0 0 0 1\n"));
  ASSERT_TRUE(WriteTum(dir.File("again.tum"), read).ok());
  EXPECT_EQ(ReadText(dir.File("again.tum")), text);
  EXPECT_EQ(dir.List(), (std::vector<std::string>{"again.tum", "out.tum"}));  // no temporaries
}

TEST(TrajectoryTest, WriteTumRejectsWhatCannotBeReadBack) {
  ScratchDir dir;
  const std::string path = dir.File("bad.tum");
  EXPECT_THAT(WriteTum(path, Trajectory()).message(), HasSubstr("no poses"));
  Trajectory nan = WithStamps({0.0, 1.0});
  nan.poses[1].pose.t.y() = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THAT(WriteTum(path, nan).message(), HasSubstr("pose 1: pose is not finite"));
  EXPECT_THAT(WriteTum(path, WithStamps({1.0, 1.0})).message(), HasSubstr("not after"));
  EXPECT_TRUE(dir.List().empty());
}

TEST(TrajectoryTest, ReadsG2oVerticesOnlyIgnoringOtherLines) {
  const Trajectory trajectory =
      TrajectoryOfText("truth.g2o",
                       "# vertices out of order, edges, FIX and an unknown tag\n"
                       "VERTEX_SE3:QUAT 5 1 2 3 0 0 0 2\n"
                       "VERTEX_SE2 2 1.5 -2 0.25\n"
                       "EDGE_SE2 2 5 1 0 0 1 0 0 1 0 1\n"
                       "EDGE_SE3:QUAT this line is not even parsed\n"
                       "FIX 2\n"
                       "PARAMS_SE3OFFSET 0 0 0 0 0 0 0 1\n"
                       "VERTEX_SE3:QUAT 4 0 0 0 0 0 0 1\n");
  ASSERT_EQ(trajectory.poses.size(), 3u);
  EXPECT_EQ(trajectory.poses[0].id, 2);
  EXPECT_EQ(trajectory.poses[0].timestamp, 2.0);
  EXPECT_EQ(trajectory.poses[0].pose.t, Eigen::Vector3d(1.5, -2.0, 0.0));
  EXPECT_NEAR(trajectory.poses[0].pose.q.z(), std::sin(0.125), 1e-15);
  EXPECT_EQ(trajectory.poses[1].id, 4);
  EXPECT_EQ(trajectory.poses[2].id, 5);
  EXPECT_EQ(trajectory.poses[2].timestamp, 5.0);
  EXPECT_EQ(trajectory.poses[2].pose.q.coeffs(), Eigen::Vector4d(0, 0, 0, 1));
}

TEST(TrajectoryTest, ReadsTheVerticesOfADatasetLikeTheGraphReader) {
  const std::string path = testing::DataPath("sphere2500.g2o");
  if (!std::ifstream(path)) GTEST_SKIP() << path << " not found";
  Trajectory trajectory;
  ASSERT_TRUE(ReadTrajectory(path, TrajectoryFormat::kAuto, &trajectory).ok());
  PoseGraph graph(&BuiltinRegistry());
  ASSERT_TRUE(ReadGraph(path, GraphFormat::kAuto, ReadOptions(), &graph, nullptr).ok());
  const Trajectory expected = TrajectoryFromGraph(graph);
  ASSERT_EQ(trajectory.poses.size(), 2500u);
  ASSERT_EQ(trajectory.poses.size(), expected.poses.size());
  for (size_t i = 0; i < expected.poses.size(); ++i) {
    ASSERT_EQ(trajectory.poses[i].id, expected.poses[i].id);
    ASSERT_EQ(trajectory.poses[i].pose.t, expected.poses[i].pose.t);
    ASSERT_EQ(trajectory.poses[i].pose.q.coeffs(), expected.poses[i].pose.q.coeffs());
  }
}

// Each bad file: the read fails with a message holding `expected`, and the output is untouched.
void ExpectReadError(const std::string& name, const std::string& text,
                     const std::string& expected) {
  ScratchDir dir;
  const std::string path = dir.File(name);
  WriteText(path, text);
  Trajectory trajectory = Sentinel();
  const Status status = ReadTrajectory(path, TrajectoryFormat::kAuto, &trajectory);
  EXPECT_FALSE(status.ok()) << name << ":\n" << text;
  EXPECT_THAT(status.message(), HasSubstr(path + expected)) << text;
  ExpectSentinel(trajectory);
}

TEST(TrajectoryTest, BadTumInputNamesPathAndLine) {
  ExpectReadError("a.tum", "", ": no poses");
  ExpectReadError("a.tum", "# only a comment\n\n", ": no poses");
  ExpectReadError("a.tum", "# c\n0 0 0 0 0 0 0 1\n1 0 0 0 0 0 1\n", ":3: expected 8 fields");
  ExpectReadError("a.tum", "0 0 0 0 0 0 0 1 9\n", ":1: expected 8 fields");
  ExpectReadError("a.tum", "0 0 nan 0 0 0 0 1\n", ":1: non-finite number: 'nan'");
  ExpectReadError("a.tum", "0 0 0 0 0 0 0 1\n1 0 0 0 0 0 0 inf\n", ":2: non-finite number");
  ExpectReadError("a.tum", "0 0 0 0 0 0 0 x1\n", ":1: not a number: 'x1'");
  ExpectReadError("a.tum", "0 0 0 0 0 0 0 0\n", ":1: quaternion (qx qy qz qw) is zero");
  ExpectReadError("a.tum", "1 0 0 0 0 0 0 1\n1 0 0 0 0 0 0 1\n", ":2: timestamp 1 is not after");
  ExpectReadError("a.tum", "2 0 0 0 0 0 0 1\n1 0 0 0 0 0 0 1\n", ":2: timestamp 1 is not after");
}

TEST(TrajectoryTest, BadG2oInputNamesPathAndLine) {
  ExpectReadError("a.g2o", "", ": no VERTEX_SE2 or VERTEX_SE3:QUAT lines");
  ExpectReadError("a.g2o", "EDGE_SE2 0 1 1 0 0 1 0 0 1 0 1\n", ": no VERTEX_SE2");
  ExpectReadError("a.g2o", "VERTEX_SE2 0 0 0 0\nVERTEX_SE2 1 0 0\n",
                  ":2: VERTEX_SE2: expected 4 fields");
  ExpectReadError("a.g2o", "VERTEX_SE2 0 0 0 0\nVERTEX_SE3:QUAT 0 0 0 0 0 0 0 1\n",
                  ":2: VERTEX_SE3:QUAT: duplicate vertex id 0");
  ExpectReadError("a.g2o", "VERTEX_SE2 0 0 NaN 0\n", ":1: VERTEX_SE2: non-finite number");
  ExpectReadError("a.g2o", "VERTEX_SE3:QUAT 3 0 0 0 0 0 0 0\n",
                  ":1: VERTEX_SE3:QUAT: vertex 3: vertex quaternion is zero");
}

// Ids beyond 2^53 would read as equal timestamps (4611686018427387911 and ...913 are one
// double); the first such line is refused, 2^53 itself still reads exactly.
TEST(TrajectoryTest, G2oIdsBeyondExactTimestampsAreRefusedAtTheirLine) {
  ExpectReadError("a.g2o",
                  "VERTEX_SE2 1 0 0 0\nVERTEX_SE2 4611686018427387911 0 0 0\n"
                  "VERTEX_SE2 4611686018427387913 1 0 0\n",
                  ":2: VERTEX_SE2: vertex id 4611686018427387911 is beyond 2^53");
  ExpectReadError("a.g2o", "VERTEX_SE2 -9007199254740993 0 0 0\n",
                  ":1: VERTEX_SE2: vertex id -9007199254740993 is beyond 2^53");
  const Trajectory exact = TrajectoryOfText(
      "b.g2o", "VERTEX_SE2 9007199254740991 0 0 0\nVERTEX_SE2 9007199254740992 1 0 0\n");
  ASSERT_EQ(exact.poses.size(), 2u);
  EXPECT_EQ(exact.poses[1].id, 9007199254740992);
  EXPECT_EQ(exact.poses[1].timestamp, 9007199254740992.0);
  EXPECT_LT(exact.poses[0].timestamp, exact.poses[1].timestamp);
}

// A stream reads as the file it is named after (what the TUM fuzzer feeds).
TEST(TrajectoryTest, ReadsFromAStreamUnderItsName) {
  std::istringstream good("# t x y z qx qy qz qw\n1 0 0 0 0 0 0 1\n2 1 0 0 0 0 0 1\n");
  Trajectory trajectory;
  ASSERT_TRUE(ReadTrajectoryFromStream(good, "in.tum", TrajectoryFormat::kAuto, &trajectory).ok());
  ASSERT_EQ(trajectory.poses.size(), 2u);
  EXPECT_EQ(trajectory.poses[1].timestamp, 2.0);
  std::istringstream bad("1 0 0 0 0 0 0\n");
  EXPECT_THAT(
      ReadTrajectoryFromStream(bad, "in.tum", TrajectoryFormat::kTum, &trajectory).message(),
      HasSubstr("in.tum:1: expected 8 fields"));
}

TEST(TrajectoryTest, MissingFileIsNotFound) {
  ScratchDir dir;
  Trajectory trajectory = Sentinel();
  const Status status =
      ReadTrajectory(dir.File("missing.tum"), TrajectoryFormat::kAuto, &trajectory);
  EXPECT_EQ(status.code(), Status::Code::kNotFound);
  EXPECT_THAT(status.message(), HasSubstr("missing.tum: cannot open"));
  ExpectSentinel(trajectory);
  EXPECT_FALSE(ReadTrajectory(dir.File("missing.csv"), TrajectoryFormat::kAuto, &trajectory).ok());
  ExpectSentinel(trajectory);
}

TEST(TrajectoryAssociationTest, ByIdPairsSharedIdsInEstimateOrder) {
  Trajectory estimate, groundtruth;
  for (VertexId id : {0, 1, 2, 3, 4}) {
    estimate.poses.push_back(Stamped(id, id, Eigen::Vector3d(id, 0, 0)));
  }
  for (VertexId id : {6, 4, 2, 3, 5}) {
    groundtruth.poses.push_back(Stamped(id, id, Eigen::Vector3d(0, id, 0)));
  }
  std::vector<PosePair> pairs;
  ASSERT_TRUE(AssociateById(estimate, groundtruth, &pairs).ok());
  ASSERT_EQ(pairs.size(), 3u);
  for (int k = 0; k < 3; ++k) {
    EXPECT_EQ(pairs[k].estimate.id, k + 2);
    EXPECT_EQ(pairs[k].groundtruth.id, k + 2);
    EXPECT_EQ(pairs[k].estimate.pose.t.x(), k + 2);
    EXPECT_EQ(pairs[k].groundtruth.pose.t.y(), k + 2);
  }
}

TEST(TrajectoryAssociationTest, ByIdFailsWithoutSharedIdsOrOnDuplicates) {
  Trajectory estimate = WithStamps({0, 1, 2});
  Trajectory groundtruth = WithStamps({0, 1});
  for (StampedPose& stamped : groundtruth.poses) stamped.id += 10;
  std::vector<PosePair> pairs(1);
  Status status = AssociateById(estimate, groundtruth, &pairs);
  EXPECT_THAT(status.message(), HasSubstr("no id is shared by the estimate (3 poses) and the "
                                          "ground truth (2 poses)"));
  EXPECT_EQ(pairs.size(), 1u);  // untouched
  EXPECT_FALSE(AssociateById(estimate, Trajectory(), &pairs).ok());
  groundtruth.poses[1].id = 10;
  EXPECT_THAT(AssociateById(estimate, groundtruth, &pairs).message(), HasSubstr("id 10 twice"));
}

TEST(TrajectoryAssociationTest, ByTimestampTakesNearestWithinToleranceEachOnce) {
  // 0 <-> 0.01; 1.0 loses 1.01 to 1.012 (0.002 < 0.01); 2.0 has nothing within 0.02 (2.03).
  const Trajectory estimate = WithStamps({0.0, 1.0, 1.012, 2.0});
  const Trajectory groundtruth = WithStamps({0.01, 1.01, 2.03, 5.0});
  std::vector<PosePair> pairs;
  ASSERT_TRUE(AssociateByTimestamp(estimate, groundtruth, 0.02, &pairs).ok());
  ASSERT_EQ(pairs.size(), 2u);
  EXPECT_EQ(pairs[0].estimate.timestamp, 0.0);
  EXPECT_EQ(pairs[0].groundtruth.timestamp, 0.01);
  EXPECT_EQ(pairs[1].estimate.timestamp, 1.012);
  EXPECT_EQ(pairs[1].groundtruth.timestamp, 1.01);
  // A wider tolerance: 2.0 now gets 2.03; 1.0 still has only 1.01, already taken.
  ASSERT_TRUE(AssociateByTimestamp(estimate, groundtruth, 0.05, &pairs).ok());
  ASSERT_EQ(pairs.size(), 3u);
  EXPECT_EQ(pairs[2].estimate.timestamp, 2.0);
  EXPECT_EQ(pairs[2].groundtruth.timestamp, 2.03);
}

TEST(TrajectoryAssociationTest, ByTimestampToleranceIsInclusive) {
  // 0.25 is exact in binary: a difference of exactly max_difference matches, 0 means equal.
  const Trajectory estimate = WithStamps({1.0, 2.0});
  const Trajectory groundtruth = WithStamps({1.25, 2.0});
  std::vector<PosePair> pairs;
  ASSERT_TRUE(AssociateByTimestamp(estimate, groundtruth, 0.25, &pairs).ok());
  EXPECT_EQ(pairs.size(), 2u);
  ASSERT_TRUE(AssociateByTimestamp(estimate, groundtruth, 0.0, &pairs).ok());
  ASSERT_EQ(pairs.size(), 1u);
  EXPECT_EQ(pairs[0].estimate.timestamp, 2.0);
  ASSERT_TRUE(AssociateByTimestamp(estimate, groundtruth, 0.2499, &pairs).ok());
  EXPECT_EQ(pairs.size(), 1u);
}

// The association before it streamed: every pair within the window, sorted by (difference,
// estimate index, ground-truth index), taken greedily. The reference for the heap of adjacent
// pairs on small inputs.
std::vector<std::pair<size_t, size_t>> AllPairsGreedy(const Trajectory& estimate,
                                                      const Trajectory& groundtruth,
                                                      double max_difference) {
  std::vector<std::tuple<double, size_t, size_t>> candidates;
  for (size_t i = 0; i < estimate.poses.size(); ++i) {
    for (size_t j = 0; j < groundtruth.poses.size(); ++j) {
      const double d = std::abs(estimate.poses[i].timestamp - groundtruth.poses[j].timestamp);
      if (d <= max_difference) candidates.emplace_back(d, i, j);
    }
  }
  std::sort(candidates.begin(), candidates.end());
  std::vector<int> match(estimate.poses.size(), -1);
  std::vector<bool> used(groundtruth.poses.size(), false);
  for (const auto& [d, i, j] : candidates) {
    if (match[i] >= 0 || used[j]) continue;
    match[i] = static_cast<int>(j);
    used[j] = true;
  }
  std::vector<std::pair<size_t, size_t>> pairs;
  for (size_t i = 0; i < match.size(); ++i) {
    if (match[i] >= 0) pairs.push_back({i, static_cast<size_t>(match[i])});
  }
  return pairs;
}

// Random stamps on a grid of quarters (exact differences, so many exact ties) and windows from
// none to everything: the same pairs, in the same order, as the all-pairs greedy.
TEST(TrajectoryAssociationTest, ByTimestampEqualsTheAllPairsGreedy) {
  std::mt19937 rng(17);
  for (int trial = 0; trial < 300; ++trial) {
    std::uniform_int_distribution<int> size(1, 25), step(1, 4);
    std::vector<double> estimate_stamps, groundtruth_stamps;
    double t = 0.25 * step(rng);
    for (int k = size(rng); k > 0; --k) estimate_stamps.push_back(t += 0.25 * step(rng));
    t = 0.25 * step(rng);
    for (int k = size(rng); k > 0; --k) groundtruth_stamps.push_back(t += 0.25 * step(rng));
    const Trajectory estimate = WithStamps(estimate_stamps);
    const Trajectory groundtruth = WithStamps(groundtruth_stamps);
    for (double window : {0.0, 0.25, 0.5, 1.0, 3.0, 1e9}) {
      const std::vector<std::pair<size_t, size_t>> expected =
          AllPairsGreedy(estimate, groundtruth, window);
      std::vector<PosePair> pairs;
      const Status status = AssociateByTimestamp(estimate, groundtruth, window, &pairs);
      ASSERT_EQ(status.ok(), !expected.empty()) << status.message();
      ASSERT_EQ(pairs.size(), expected.size()) << "trial " << trial << " window " << window;
      for (size_t k = 0; k < pairs.size(); ++k) {
        EXPECT_EQ(pairs[k].estimate.id, static_cast<VertexId>(expected[k].first));
        EXPECT_EQ(pairs[k].groundtruth.id, static_cast<VertexId>(expected[k].second));
      }
    }
  }
}

TEST(TrajectoryAssociationTest, ByTimestampBadInput) {
  const Trajectory estimate = WithStamps({0.0, 1.0});
  std::vector<PosePair> pairs;
  Status status = AssociateByTimestamp(estimate, WithStamps({10.0, 11.0}), 0.02, &pairs);
  EXPECT_THAT(status.message(), HasSubstr("no estimate timestamp is within 0.02 s of a "
                                          "ground-truth timestamp (estimate 0..1, ground truth "
                                          "10..11)"));
  EXPECT_THAT(AssociateByTimestamp(estimate, Trajectory(), 0.02, &pairs).message(),
              HasSubstr("ground truth empty"));
  EXPECT_THAT(AssociateByTimestamp(estimate, estimate, -1.0, &pairs).message(),
              HasSubstr("max time difference"));
  EXPECT_FALSE(AssociateByTimestamp(estimate, estimate, std::nan(""), &pairs).ok());
  EXPECT_THAT(AssociateByTimestamp(WithStamps({1.0, 0.5}), estimate, 0.1, &pairs).message(),
              HasSubstr("estimate pose 1: timestamp 0.5 is not after"));
  EXPECT_THAT(
      AssociateByTimestamp(estimate, WithStamps({0.0, std::nan("")}), 0.1, &pairs).message(),
      HasSubstr("ground truth pose 1: timestamp is not finite"));
  EXPECT_TRUE(pairs.empty());  // never written
}

}  // namespace
}  // namespace cairn
