// CheckFactorJacobians (jacobian_check.h): every built-in factor passes at random states, a cost
// with a wrong Jacobian fails with a report, and bad arguments are a Status.
#include "cairn/solvers/jacobian_check.h"

#include <memory>
#include <random>
#include <string>

#include <ceres/sized_cost_function.h>

#include "builtin_test_util.h"
#include "cairn/core/autodiff_factor.h"
#include "cairn/core/factor_registry.h"
#include "cairn/factors/builtin_factors.h"
#include "cairn/factors/graph_builders.h"
#include "cairn/factors/pose_variables.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"

namespace cairn {
namespace {

using ::testing::HasSubstr;

SE2 RandomSE2(std::mt19937* rng) {
  return SE2(testing::Uniform(rng, -5, 5), testing::Uniform(rng, -5, 5),
             testing::Uniform(rng, -3, 3));
}

// `pose` moved by a random motion of at most 1.5 rad (see Near below for SE3).
SE2 Near(const SE2& pose, std::mt19937* rng) {
  return pose * SE2(testing::Uniform(rng, -1, 1), testing::Uniform(rng, -1, 1),
                    testing::Uniform(rng, -1.5, 1.5));
}

SE3 RandomSE3(std::mt19937* rng) {
  return SE3(Eigen::Vector3d(testing::Uniform(rng, -5, 5), testing::Uniform(rng, -5, 5),
                             testing::Uniform(rng, -5, 5)),
             testing::RandomQuaternion(rng));
}

// `pose` moved by a random motion whose rotation is at most 1.5 rad. The errors are discontinuous
// where their rotation reaches pi (the SE2 angle wraps, g2o's SE3 error flips the sign of q.vec()),
// and Ceres' numeric differences disagree with any Jacobian well before that (seen from about
// 2.5 rad), so states keep away from it, as the factors' own tests do.
SE3 Near(const SE3& pose, std::mt19937* rng) {
  const Eigen::Vector3d axis =
      Eigen::Vector3d(testing::Uniform(rng, -1, 1), testing::Uniform(rng, -1, 1),
                      testing::Uniform(rng, -1, 1))
          .normalized();
  const SE3 motion(Eigen::Vector3d(testing::Uniform(rng, -1, 1), testing::Uniform(rng, -1, 1), 0.5),
                   Eigen::Quaterniond(Eigen::AngleAxisd(testing::Uniform(rng, 0, 1.5), axis)));
  return pose * motion;
}

TEST(JacobianCheckTest, BuiltinFactorsPassAtRandomStates) {
  std::mt19937 rng(7);
  for (int trial = 0; trial < 20; ++trial) {
    PoseGraph planar(&testing::BuiltinRegistry());
    const SE2 a2 = RandomSE2(&rng), z2 = RandomSE2(&rng);
    const SE2 b2 = Near(a2 * z2, &rng);
    ASSERT_TRUE(AddPose(&planar, 0, a2).ok());
    ASSERT_TRUE(AddPose(&planar, 1, b2).ok());
    const Eigen::Matrix3d info3 = testing::RandomInformation(3, &rng);
    ASSERT_TRUE(AddRelativePose(&planar, 0, 1, z2, info3).ok());
    ASSERT_TRUE(AddPosePrior(&planar, 1, Near(b2, &rng), info3).ok());
    ASSERT_TRUE(
        AddPositionPrior(&planar, 0, Eigen::Vector2d(1, 2), testing::RandomInformation(2, &rng))
            .ok());
    for (size_t i = 0; i < planar.factors().size(); ++i) {
      const Status status = CheckFactorJacobians(planar, i);
      EXPECT_TRUE(status.ok()) << planar.factors()[i].tag << ": " << status.ToString();
    }
    PoseGraph spatial(&testing::BuiltinRegistry());
    const SE3 a = RandomSE3(&rng), z = RandomSE3(&rng);
    const SE3 b = Near(a * z, &rng);
    ASSERT_TRUE(AddPose(&spatial, 0, a).ok());
    ASSERT_TRUE(AddPose(&spatial, 1, b).ok());
    const Eigen::Matrix<double, 6, 6> info6 = testing::RandomInformation(6, &rng);
    ASSERT_TRUE(AddRelativePose(&spatial, 0, 1, z, info6).ok());
    ASSERT_TRUE(AddPosePrior(&spatial, 1, Near(b, &rng), info6).ok());
    ASSERT_TRUE(
        AddPositionPrior(&spatial, 0, Eigen::Vector3d(1, 2, 3), testing::RandomInformation(3, &rng))
            .ok());
    for (size_t i = 0; i < spatial.factors().size(); ++i) {
      const Status status = CheckFactorJacobians(spatial, i);
      EXPECT_TRUE(status.ok()) << spatial.factors()[i].tag << ": " << status.ToString();
    }
  }
}

// e = x - 1 with the Jacobian of e = 2x: the check must catch it.
class WrongJacobianCost final : public ceres::SizedCostFunction<1, 3> {
 public:
  bool Evaluate(double const* const* parameters, double* residuals,
                double** jacobians) const override {
    residuals[0] = parameters[0][0] - 1.0;
    if (jacobians != nullptr && jacobians[0] != nullptr) {
      jacobians[0][0] = 2.0;
      jacobians[0][1] = jacobians[0][2] = 0.0;
    }
    return true;
  }
};

FactorType OneBlockType(const char* tag) {
  FactorType type;
  type.name = tag;
  type.tag = tag;
  type.vertex_types = {kVertexSE2Tag};
  type.error_size = 1;
  return type;
}

struct XError {  // e = x - 1, written as an error function only
  template <typename T>
  bool operator()(const T* pose, T* error) const {
    error[0] = pose[0] - 1.0;
    return true;
  }
};

TEST(JacobianCheckTest, AWrongJacobianFailsAndARightOnePasses) {
  FactorRegistry registry;
  ASSERT_TRUE(registry.Register(PoseSE2VariableType()).ok());  // the factors' vertices
  FactorType wrong = OneBlockType("WRONG_X");
  wrong.make_cost = [](const Factor&) { return std::make_unique<WrongJacobianCost>(); };
  ASSERT_TRUE(registry.Register(std::move(wrong)).ok());
  ASSERT_TRUE(
      registry
          .Register(AutoDiffFactorType<XError, 1, 3>("x", "AUTODIFF_X", {kVertexSE2Tag}, 0,
                                                     [](const Factor&) { return XError(); }))
          .ok());
  PoseGraph graph(&registry);
  const double pose[3] = {0.5, 0.0, 0.0};
  ASSERT_TRUE(graph.AddVertex(0, VertexKind::kSE2, pose).ok());
  for (const char* tag : {"WRONG_X", "AUTODIFF_X"}) {
    Factor factor;
    factor.tag = tag;
    factor.vertices = {0};
    factor.information = Eigen::MatrixXd::Identity(1, 1) * 4.0;
    ASSERT_TRUE(graph.AddFactor(std::move(factor)).ok());
  }
  const Status wrong_status = CheckFactorJacobians(graph, 0);
  EXPECT_EQ(wrong_status.code(), Status::Code::kFailedPrecondition);
  EXPECT_THAT(wrong_status.message(), HasSubstr("WRONG_X: Jacobians differ"));
  EXPECT_TRUE(CheckFactorJacobians(graph, 1).ok());
  EXPECT_EQ(CheckFactorJacobians(graph, 2).code(), Status::Code::kInvalidArgument);
}

}  // namespace
}  // namespace cairn
