// EDGE_PRIOR_SE2_XY / EDGE_SE3_XYZ_PRIOR costs: residual = U (t - z) (g2o's error, world frame)
// for a non-diagonal information, independent of the vertex's rotation; Jacobians checked with
// ceres::GradientChecker through SE2Manifold / SE3Manifold at many random states. Both the
// direct makers and the registry path.
#include "cairn/factors/position_prior.h"

#include <initializer_list>
#include <memory>
#include <random>
#include <vector>

#include <ceres/cost_function.h>
#include <Eigen/Cholesky>

#include "cairn/core/factor.h"
#include "cairn/core/manifolds.h"
#include "cost_test_util.h"
#include "gtest/gtest.h"
#include "test_util.h"

namespace cairn {
namespace {

using testing::RandomQuaternion;
using testing::Uniform;

// Each cost (the direct maker's and the registry's) is g2o's error e = t_x - z weighted,
// U e with information = U^T U, with Jacobians that match numeric ones through `manifold`, and
// does not depend on the rotation: `turned` is x with another rotation. `ambient`: x's size.
void ExpectPositionPriorCosts(std::initializer_list<const ceres::CostFunction*> costs,
                              const ceres::Manifold& manifold, int ambient, const double* x,
                              const double* turned, const Eigen::VectorXd& z,
                              const Eigen::MatrixXd& information) {
  const Eigen::VectorXd e = Eigen::Map<const Eigen::VectorXd>(x, z.size()) - z;
  const Eigen::VectorXd expected = information.llt().matrixU() * e;
  for (const ceres::CostFunction* cost : costs) {
    ASSERT_NE(cost, nullptr);
    ASSERT_EQ(cost->num_residuals(), z.size());
    ASSERT_EQ(cost->parameter_block_sizes(), (std::vector<int32_t>{ambient}));
    const Eigen::VectorXd r = testing::Residual(*cost, {x});
    EXPECT_NEAR((r - expected).norm(), 0.0, 1e-12 * (1 + expected.norm()));
    EXPECT_NEAR(r.squaredNorm(), e.dot(information * e), 1e-9 * (1 + e.dot(information * e)));
    testing::ExpectJacobiansMatchNumeric(*cost, {&manifold}, {x});
    EXPECT_EQ(testing::Residual(*cost, {turned}), r);
  }
}

TEST(PositionPriorSE2Test, ResidualsAndJacobiansAtRandomStates) {
  const FactorType* type =
      testing::RegisteredPriorType(kPositionPriorSE2Tag, kVertexSE2Tag, /*position_only=*/true);
  ASSERT_NE(type, nullptr);
  const SE2Manifold manifold;
  testing::ForEachTrial(51, 50, [&](std::mt19937* rng, int /*trial*/) {
    const Eigen::Vector2d z(Uniform(rng, -100, 100), Uniform(rng, -100, 100));
    double x[3] = {z.x() + Uniform(rng, -5, 5), z.y() + Uniform(rng, -5, 5),
                   Uniform(rng, -M_PI, M_PI)};
    const Eigen::Matrix2d information = testing::RandomInformation(2, rng, 4.0);
    const double turned[3] = {x[0], x[1], x[2] + 1.0};
    const std::unique_ptr<ceres::CostFunction> direct = MakePositionPriorSE2Cost(z, information);
    const std::unique_ptr<ceres::CostFunction> registered =
        type->make_cost(MakeFactor(kPositionPriorSE2Tag, {7}, {z.x(), z.y()}, information));
    ExpectPositionPriorCosts({direct.get(), registered.get()}, manifold, 3, x, turned, z,
                             information);
  });
}

TEST(PositionPriorSE3Test, ResidualsAndJacobiansAtRandomStates) {
  const FactorType* type =
      testing::RegisteredPriorType(kPositionPriorSE3Tag, kVertexSE3Tag, /*position_only=*/true);
  ASSERT_NE(type, nullptr);
  const SE3Manifold manifold;
  testing::ForEachTrial(52, 50, [&](std::mt19937* rng, int /*trial*/) {
    const Eigen::Vector3d z(Uniform(rng, -100, 100), Uniform(rng, -100, 100),
                            Uniform(rng, -10, 10));
    const Eigen::Quaterniond q = RandomQuaternion(rng);
    double x[7] = {z.x() + Uniform(rng, -5, 5),
                   z.y() + Uniform(rng, -5, 5),
                   z.z() + Uniform(rng, -5, 5),
                   q.x(),
                   q.y(),
                   q.z(),
                   q.w()};
    const Eigen::Matrix3d information = testing::RandomInformation(3, rng, 4.0);
    const Eigen::Quaterniond other = RandomQuaternion(rng);
    const double turned[7] = {x[0], x[1], x[2], other.x(), other.y(), other.z(), other.w()};
    const std::unique_ptr<ceres::CostFunction> direct = MakePositionPriorSE3Cost(z, information);
    const std::unique_ptr<ceres::CostFunction> registered =
        type->make_cost(MakeFactor(kPositionPriorSE3Tag, {7}, {z.x(), z.y(), z.z()}, information));
    ExpectPositionPriorCosts({direct.get(), registered.get()}, manifold, 7, x, turned, z,
                             information);
  });
}

}  // namespace
}  // namespace cairn
