// ATE and RPE against values computed by hand on 3-5 pose trajectories, error statistics as
// numpy computes them, Umeyama alignment recovering known rigid and similarity transforms, and
// the inputs alignment and RPE refuse (too few pairs, degenerate points, non-finite values).
#include "cairn/toolkit/trajectory_evaluation.h"

#include <cmath>
#include <limits>
#include <random>
#include <vector>

#include "cairn/toolkit/trajectory.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "test_util.h"

namespace cairn {
namespace {

using ::testing::HasSubstr;

SE3 Pose(double x, double y, double z, double yaw = 0.0) {
  return SE3(Eigen::Vector3d(x, y, z),
             Eigen::Quaterniond(Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ())));
}

// Pairs estimate[k] with groundtruth[k], timestamp and id k.
std::vector<PosePair> Pairs(const std::vector<SE3>& estimate, const std::vector<SE3>& groundtruth) {
  EXPECT_EQ(estimate.size(), groundtruth.size());
  std::vector<PosePair> pairs;
  for (size_t k = 0; k < estimate.size(); ++k) {
    PosePair pair;
    pair.estimate = {static_cast<double>(k), static_cast<VertexId>(k), estimate[k]};
    pair.groundtruth = {static_cast<double>(k), static_cast<VertexId>(k), groundtruth[k]};
    pairs.push_back(pair);
  }
  return pairs;
}

// x -> scale * rotation * x + translation on positions, rotation applied to orientations.
std::vector<SE3> Transformed(const std::vector<SE3>& poses, const Eigen::Quaterniond& rotation,
                             const Eigen::Vector3d& translation, double scale) {
  std::vector<SE3> out;
  for (const SE3& pose : poses) {
    out.emplace_back(scale * (rotation * pose.t) + translation, (rotation * pose.q).normalized());
  }
  return out;
}

std::vector<SE3> RandomPoses(int count, std::mt19937* rng) {
  std::vector<SE3> poses;
  for (int i = 0; i < count; ++i) {
    poses.emplace_back(Eigen::Vector3d(testing::Uniform(rng, -5, 5), testing::Uniform(rng, -5, 5),
                                       testing::Uniform(rng, -2, 2)),
                       testing::RandomQuaternion(rng));
  }
  return poses;
}

TEST(TrajectoryEvaluationTest, StatisticsAreNumpys) {
  ErrorStatistics s;
  ASSERT_TRUE(ComputeErrorStatistics({3.0, 4.0, 0.0, 5.0}, &s).ok());
  EXPECT_EQ(s.count, 4);
  EXPECT_DOUBLE_EQ(s.rmse, std::sqrt(12.5));  // sqrt((9 + 16 + 0 + 25) / 4)
  EXPECT_DOUBLE_EQ(s.mean, 3.0);
  EXPECT_DOUBLE_EQ(s.median, 3.5);          // mean of the middle two
  EXPECT_DOUBLE_EQ(s.std, std::sqrt(3.5));  // population: (0 + 1 + 9 + 4) / 4
  EXPECT_EQ(s.min, 0.0);
  EXPECT_EQ(s.max, 5.0);
  ASSERT_TRUE(ComputeErrorStatistics({2.0, 1.0, 5.0}, &s).ok());
  EXPECT_DOUBLE_EQ(s.median, 2.0);
  EXPECT_DOUBLE_EQ(s.mean, 8.0 / 3.0);
  EXPECT_DOUBLE_EQ(s.std, std::sqrt(26.0) / 3.0);
  EXPECT_DOUBLE_EQ(s.rmse, std::sqrt(10.0));
  EXPECT_FALSE(ComputeErrorStatistics({}, &s).ok());
  EXPECT_FALSE(ComputeErrorStatistics({1.0, std::nan("")}, &s).ok());
}

TEST(TrajectoryEvaluationTest, AteWithoutAlignmentByHand) {
  // Offsets of lengths 3, 4, 0, 5 from the ground truth.
  const std::vector<SE3> groundtruth = {Pose(0, 0, 0), Pose(1, 0, 0), Pose(2, 0, 0), Pose(3, 1, 0)};
  const std::vector<SE3> estimate = {Pose(3, 0, 0), Pose(1, 4, 0), Pose(2, 0, 0), Pose(6, 5, 0)};
  AteResult ate;
  ASSERT_TRUE(ComputeAte(Pairs(estimate, groundtruth), AlignmentType::kNone, &ate).ok());
  EXPECT_THAT(ate.errors, ::testing::ElementsAre(3.0, 4.0, 0.0, 5.0));
  EXPECT_DOUBLE_EQ(ate.statistics.rmse, std::sqrt(12.5));
  EXPECT_DOUBLE_EQ(ate.statistics.mean, 3.0);
  EXPECT_DOUBLE_EQ(ate.statistics.median, 3.5);
  EXPECT_EQ(ate.alignment.scale, 1.0);
  EXPECT_TRUE(ate.alignment.rotation.isIdentity(0.0));
}

TEST(TrajectoryEvaluationTest, AteAfterRigidAndSimilarityAlignmentByHand) {
  // The estimate is the ground-truth square (+-1, +-1, 0) scaled by 1.1 about its centre, then
  // moved rigidly. By symmetry the best rigid fit undoes only the motion, leaving each corner
  // 0.1 * sqrt(2) off; the best similarity also undoes the scale, leaving 0.
  const std::vector<SE3> square = {Pose(1, 1, 0), Pose(-1, 1, 0), Pose(-1, -1, 0), Pose(1, -1, 0)};
  const Eigen::Quaterniond rotation(Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, 3).normalized()));
  const Eigen::Vector3d translation(10, -20, 5);
  const std::vector<PosePair> pairs =
      Pairs(Transformed(square, rotation, translation, 1.1), square);

  AteResult rigid;
  ASSERT_TRUE(ComputeAte(pairs, AlignmentType::kSE3, &rigid).ok());
  ASSERT_EQ(rigid.errors.size(), 4u);
  for (double error : rigid.errors) EXPECT_NEAR(error, 0.1 * std::sqrt(2.0), 1e-12);
  EXPECT_NEAR(rigid.statistics.rmse, 0.1 * std::sqrt(2.0), 1e-12);
  EXPECT_NEAR(rigid.statistics.std, 0.0, 1e-12);
  EXPECT_EQ(rigid.alignment.scale, 1.0);
  EXPECT_NEAR(rigid.alignment.RotationAngle(), 0.7, 1e-12);
  EXPECT_TRUE(rigid.alignment.rotation.isApprox(rotation.conjugate().toRotationMatrix(), 1e-12));

  AteResult similarity;
  ASSERT_TRUE(ComputeAte(pairs, AlignmentType::kSim3, &similarity).ok());
  EXPECT_NEAR(similarity.alignment.scale, 1.0 / 1.1, 1e-12);
  EXPECT_NEAR(similarity.statistics.max, 0.0, 1e-12);
}

TEST(TrajectoryEvaluationTest, UmeyamaRecoversAKnownRigidTransform) {
  std::mt19937 rng(3);
  const std::vector<SE3> estimate = RandomPoses(10, &rng);
  const Eigen::Quaterniond rotation = testing::RandomQuaternion(&rng);
  const Eigen::Vector3d translation(3.0, -1.5, 42.0);
  const std::vector<PosePair> pairs =
      Pairs(estimate, Transformed(estimate, rotation, translation, 1.0));
  Alignment alignment;
  ASSERT_TRUE(AlignTrajectories(pairs, AlignmentType::kSE3, &alignment).ok());
  EXPECT_EQ(alignment.scale, 1.0);
  EXPECT_LT((alignment.rotation - rotation.toRotationMatrix()).cwiseAbs().maxCoeff(), 1e-9);
  EXPECT_LT((alignment.translation - translation).cwiseAbs().maxCoeff(), 1e-9);
  EXPECT_LT((alignment.rotation.transpose() * alignment.rotation - Eigen::Matrix3d::Identity())
                .cwiseAbs()
                .maxCoeff(),
            1e-12);
  AteResult ate;
  ASSERT_TRUE(ComputeAte(pairs, AlignmentType::kSE3, &ate).ok());
  EXPECT_LT(ate.statistics.max, 1e-9);
  // The aligned pose is the ground truth's, orientation included.
  const SE3 moved = alignment.Apply(pairs[4].estimate.pose);
  EXPECT_LT((moved.t - pairs[4].groundtruth.pose.t).norm(), 1e-9);
  EXPECT_LT(moved.q.angularDistance(pairs[4].groundtruth.pose.q), 1e-9);
}

TEST(TrajectoryEvaluationTest, UmeyamaRecoversAKnownSimilarityTransform) {
  std::mt19937 rng(5);
  const std::vector<SE3> estimate = RandomPoses(8, &rng);
  const Eigen::Quaterniond rotation = testing::RandomQuaternion(&rng);
  const Eigen::Vector3d translation(-7.0, 0.25, 1.0);
  const double scale = 2.5;
  const std::vector<PosePair> pairs =
      Pairs(estimate, Transformed(estimate, rotation, translation, scale));
  Alignment alignment;
  ASSERT_TRUE(AlignTrajectories(pairs, AlignmentType::kSim3, &alignment).ok());
  EXPECT_NEAR(alignment.scale, scale, 1e-9);
  EXPECT_LT((alignment.rotation - rotation.toRotationMatrix()).cwiseAbs().maxCoeff(), 1e-9);
  EXPECT_LT((alignment.translation - translation).cwiseAbs().maxCoeff(), 1e-9);
  AteResult ate;
  ASSERT_TRUE(ComputeAte(pairs, AlignmentType::kSim3, &ate).ok());
  EXPECT_LT(ate.statistics.max, 1e-9);
  // A rigid fit cannot absorb the scale.
  ASSERT_TRUE(ComputeAte(pairs, AlignmentType::kSE3, &ate).ok());
  EXPECT_EQ(ate.alignment.scale, 1.0);
  EXPECT_GT(ate.statistics.rmse, 1.0);
}

TEST(TrajectoryEvaluationTest, AlignmentRefusesTooFewOrDegeneratePairs) {
  Alignment alignment;
  alignment.scale = 7.0;  // sentinel: untouched on error
  const std::vector<SE3> two = {Pose(0, 0, 0), Pose(1, 0, 0)};
  Status status = AlignTrajectories(Pairs(two, two), AlignmentType::kSE3, &alignment);
  EXPECT_THAT(status.message(), HasSubstr("se3 alignment needs at least 3 matched poses, got 2"));
  EXPECT_THAT(AlignTrajectories({}, AlignmentType::kSim3, &alignment).message(),
              HasSubstr("got 0"));
  const std::vector<SE3> line = {Pose(0, 0, 0), Pose(1, 1, 1), Pose(2, 2, 2), Pose(-3, -3, -3)};
  status = AlignTrajectories(Pairs(line, line), AlignmentType::kSE3, &alignment);
  EXPECT_THAT(status.message(), HasSubstr("collinear"));
  const std::vector<SE3> point = {Pose(5, 5, 5), Pose(5, 5, 5), Pose(5, 5, 5)};
  const std::vector<SE3> triangle = {Pose(0, 0, 0), Pose(1, 0, 0), Pose(0, 1, 0)};
  EXPECT_THAT(AlignTrajectories(Pairs(point, triangle), AlignmentType::kSim3, &alignment).message(),
              HasSubstr("coincide"));
  std::vector<SE3> nan = triangle;
  nan[1].t.z() = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THAT(AlignTrajectories(Pairs(nan, triangle), AlignmentType::kSE3, &alignment).message(),
              HasSubstr("not finite"));
  EXPECT_EQ(alignment.scale, 7.0);
  // Without alignment nothing is needed.
  ASSERT_TRUE(AlignTrajectories(Pairs(two, two), AlignmentType::kNone, &alignment).ok());
  EXPECT_EQ(alignment.scale, 1.0);
  AteResult ate;
  EXPECT_THAT(ComputeAte(Pairs(two, two), AlignmentType::kSE3, &ate).message(),
              HasSubstr("at least 3"));
  EXPECT_FALSE(ComputeAte(Pairs(nan, triangle), AlignmentType::kNone, &ate).ok());
}

TEST(TrajectoryEvaluationTest, RpeByHand) {
  // Ground truth: 1 m steps along x. Estimate: the first step is 1.2 m, the second turns by
  // 0.3 rad on the spot, the third is exact (1 m forward in the turned frame).
  const double theta = 0.3;
  const std::vector<SE3> groundtruth = {Pose(0, 0, 0), Pose(1, 0, 0), Pose(2, 0, 0), Pose(3, 0, 0)};
  const std::vector<SE3> estimate = {Pose(0, 0, 0), Pose(1.2, 0, 0), Pose(2.2, 0, 0, theta),
                                     Pose(2.2 + std::cos(theta), std::sin(theta), 0, theta)};
  const std::vector<PosePair> pairs = Pairs(estimate, groundtruth);

  RpeResult rpe;
  ASSERT_TRUE(ComputeRpe(pairs, 1, Alignment(), &rpe).ok());
  EXPECT_EQ(rpe.delta, 1);
  ASSERT_EQ(rpe.translation_errors.size(), 3u);
  EXPECT_NEAR(rpe.translation_errors[0], 0.2, 1e-12);
  EXPECT_NEAR(rpe.translation_errors[1], 0.0, 1e-12);
  EXPECT_NEAR(rpe.translation_errors[2], 0.0, 1e-12);
  EXPECT_NEAR(rpe.rotation_errors[0], 0.0, 1e-12);
  EXPECT_NEAR(rpe.rotation_errors[1], theta, 1e-12);
  EXPECT_NEAR(rpe.rotation_errors[2], 0.0, 1e-12);
  EXPECT_NEAR(rpe.translation.rmse, 0.2 / std::sqrt(3.0), 1e-12);
  EXPECT_NEAR(rpe.translation.mean, 0.2 / 3.0, 1e-12);
  EXPECT_NEAR(rpe.rotation.max, theta, 1e-12);
  EXPECT_EQ(rpe.rotation.count, 3);

  // delta 2: E_0 = (Q0^-1 Q2)^-1 (P0^-1 P2) = [0.2 0 0], yaw theta. (TUM's script order,
  // (P0^-1 P2)(Q0^-1 Q2)^-1, would give |(2.2 - 2 cos theta, -2 sin theta)| instead.)
  // E_1 = (Q1^-1 Q3)^-1 (P1^-1 P3) = [cos theta - 1, sin theta, 0], |.| = 2 sin(theta / 2).
  ASSERT_TRUE(ComputeRpe(pairs, 2, Alignment(), &rpe).ok());
  ASSERT_EQ(rpe.translation_errors.size(), 2u);
  EXPECT_NEAR(rpe.translation_errors[0], 0.2, 1e-12);
  EXPECT_NEAR(rpe.translation_errors[1], 2.0 * std::sin(theta / 2.0), 1e-12);
  EXPECT_NEAR(rpe.rotation_errors[0], theta, 1e-12);
  EXPECT_NEAR(rpe.rotation_errors[1], theta, 1e-12);
}

TEST(TrajectoryEvaluationTest, RpeIgnoresRigidMotionAndUsesTheAlignmentScale) {
  std::mt19937 rng(11);
  const std::vector<SE3> groundtruth = RandomPoses(5, &rng);
  const Eigen::Quaterniond rotation = testing::RandomQuaternion(&rng);
  RpeResult rpe;
  // A rigidly moved copy has no relative error, aligned or not.
  const std::vector<PosePair> moved =
      Pairs(Transformed(groundtruth, rotation, Eigen::Vector3d(1, 2, 3), 1.0), groundtruth);
  ASSERT_TRUE(ComputeRpe(moved, 1, Alignment(), &rpe).ok());
  EXPECT_LT(rpe.translation.max, 1e-12);
  EXPECT_LT(rpe.rotation.max, 1e-12);
  // A half-size copy: relative translations are half the truth's until the scale is applied.
  const std::vector<PosePair> half =
      Pairs(Transformed(groundtruth, rotation, Eigen::Vector3d::Zero(), 0.5), groundtruth);
  ASSERT_TRUE(ComputeRpe(half, 1, Alignment(), &rpe).ok());
  const double step = (groundtruth[0].Between(groundtruth[1])).t.norm();
  EXPECT_NEAR(rpe.translation_errors[0], 0.5 * step, 1e-12);
  AteResult ate;
  ASSERT_TRUE(ComputeAte(half, AlignmentType::kSim3, &ate).ok());
  EXPECT_NEAR(ate.alignment.scale, 2.0, 1e-12);
  ASSERT_TRUE(ComputeRpe(half, 1, ate.alignment, &rpe).ok());
  EXPECT_LT(rpe.translation.max, 1e-9);
}

TEST(TrajectoryEvaluationTest, RpeRefusesBadDeltaOrTooFewPairs) {
  const std::vector<SE3> three = {Pose(0, 0, 0), Pose(1, 0, 0), Pose(2, 0, 0)};
  RpeResult rpe;
  rpe.delta = 9;  // sentinel
  EXPECT_THAT(ComputeRpe(Pairs(three, three), 0, Alignment(), &rpe).message(),
              HasSubstr("delta must be >= 1, got 0"));
  EXPECT_THAT(ComputeRpe(Pairs(three, three), 3, Alignment(), &rpe).message(),
              HasSubstr("RPE with delta 3 needs at least 4 matched poses, got 3"));
  // The largest int: its message must not compute delta + 1 in int (undefined behaviour).
  EXPECT_THAT(
      ComputeRpe(Pairs(three, three), std::numeric_limits<int>::max(), Alignment(), &rpe).message(),
      HasSubstr("needs at least 2147483648 matched poses, got 3"));
  EXPECT_EQ(rpe.delta, 9);
  ASSERT_TRUE(ComputeRpe(Pairs(three, three), 2, Alignment(), &rpe).ok());
  EXPECT_EQ(rpe.translation.count, 1);
}

TEST(TrajectoryEvaluationTest, IdentityAlignmentLeavesPosesBitExact) {
  std::mt19937 rng(13);
  for (const SE3& pose : RandomPoses(100, &rng)) {
    const SE3 moved = Alignment().Apply(pose);
    EXPECT_EQ(moved.t, pose.t);
    EXPECT_EQ(moved.q.coeffs(), pose.q.coeffs());
  }
}

TEST(TrajectoryEvaluationTest, AlignmentNames) {
  testing::ExpectParses<AlignmentType>(ParseAlignmentType, {{"sim3", AlignmentType::kSim3},
                                                            {"se3", AlignmentType::kSE3},
                                                            {"none", AlignmentType::kNone}});
  AlignmentType type;
  EXPECT_THAT(ParseAlignmentType("affine", &type).message(), HasSubstr("'affine'"));
  EXPECT_STREQ(AlignmentTypeName(AlignmentType::kSim3), "sim3");
}

}  // namespace
}  // namespace cairn
