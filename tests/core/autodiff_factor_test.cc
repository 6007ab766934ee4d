// A factor written as its error function (autodiff_factor.h): the framework weights it by the
// square-root information, so its residuals' squared norm is e^T * information * e, and the type
// reads and writes the default file layout.
#include "cairn/core/autodiff_factor.h"

#include <random>
#include <sstream>
#include <string>

#include <Eigen/Cholesky>

#include "cairn/core/graph_io.h"
#include "cairn/core/pose_graph.h"
#include "core_test_util.h"
#include "gtest/gtest.h"
#include "test_util.h"

namespace cairn {
namespace {

// e = R_a^T (t_b - t_a) - z for two SE2 poses: b's position seen from a, against a measured one.
struct SeenFromError {
  Eigen::Vector2d z;
  template <typename T>
  bool operator()(const T* a, const T* b, T* error) const {
    using std::cos;
    using std::sin;
    const T dx = b[0] - a[0], dy = b[1] - a[1];
    error[0] = cos(a[2]) * dx + sin(a[2]) * dy - z.x();
    error[1] = -sin(a[2]) * dx + cos(a[2]) * dy - z.y();
    return true;
  }
};

FactorType SeenFromType() {
  return AutoDiffFactorType<SeenFromError, 2, 3, 3>(
      "seen_from", "EDGE_SEEN_FROM", {kVertexSE2Tag, kVertexSE2Tag}, 2, [](const Factor& f) {
        return SeenFromError{Eigen::Vector2d(f.measurement[0], f.measurement[1])};
      });
}

TEST(AutoDiffFactorTest, ResidualIsTheWeightedError) {
  const FactorType type = SeenFromType();
  EXPECT_EQ(type.error_size, 2);
  std::mt19937 rng(3);
  for (int trial = 0; trial < 10; ++trial) {
    Factor factor;
    factor.tag = type.tag;
    factor.vertices = {0, 1};
    factor.measurement = {testing::Uniform(&rng, -2, 2), testing::Uniform(&rng, -2, 2)};
    factor.information = testing::RandomInformation(2, &rng);
    const double a[3] = {testing::Uniform(&rng, -3, 3), testing::Uniform(&rng, -3, 3),
                         testing::Uniform(&rng, -3, 3)};
    const double b[3] = {testing::Uniform(&rng, -3, 3), testing::Uniform(&rng, -3, 3), 0.1};
    const std::unique_ptr<ceres::CostFunction> cost = type.make_cost(factor);
    ASSERT_EQ(cost->num_residuals(), 2);
    const double* blocks[2] = {a, b};
    double residual[2];
    ASSERT_TRUE(cost->Evaluate(blocks, residual, nullptr));
    // Independently: e in a's frame with an Eigen rotation.
    const Eigen::Vector2d e =
        Eigen::Rotation2Dd(a[2]).inverse() * Eigen::Vector2d(b[0] - a[0], b[1] - a[1]) -
        Eigen::Vector2d(factor.measurement[0], factor.measurement[1]);
    const Eigen::Vector2d expected = Eigen::Matrix2d(factor.information).llt().matrixU() * e;
    EXPECT_NEAR(residual[0], expected[0], 1e-12 * (1 + expected.norm()));
    EXPECT_NEAR(residual[1], expected[1], 1e-12 * (1 + expected.norm()));
    const double chi2 = e.dot(factor.information * e);
    EXPECT_NEAR(residual[0] * residual[0] + residual[1] * residual[1], chi2, 1e-12 * (1 + chi2));
  }
}

TEST(AutoDiffFactorTest, BadInformationMakesNoCost) {
  const SeenFromError error{Eigen::Vector2d(1, 2)};
  EXPECT_EQ((MakeAutoDiffCost<SeenFromError, 2, 3, 3>(error, Eigen::Matrix3d::Identity())),
            nullptr);
  EXPECT_EQ((MakeAutoDiffCost<SeenFromError, 2, 3, 3>(error, -Eigen::Matrix2d::Identity())),
            nullptr);
  EXPECT_NE((MakeAutoDiffCost<SeenFromError, 2, 3, 3>(error, Eigen::Matrix2d::Identity())),
            nullptr);
}

TEST(AutoDiffFactorTest, ReadsAndWritesTheDefaultLayout) {
  FactorRegistry registry;
  ASSERT_TRUE(registry.Register(testing::TestPoseSE2Type()).ok());  // its vertices' variable type
  ASSERT_TRUE(registry.Register(SeenFromType()).ok());
  PoseGraph graph(&registry);
  const std::string text =
      "VERTEX_SE2 0 0 0 0\n"
      "VERTEX_SE2 1 1 2 0\n"
      "EDGE_SEEN_FROM 0 1 1 2 4 1 3\n";
  std::istringstream in(text);
  ASSERT_TRUE(
      ReadGraphFromStream(in, "inline.g2o", GraphFormat::kG2o, ReadOptions(), &graph, nullptr)
          .ok());
  ASSERT_EQ(graph.factors().size(), 1u);
  EXPECT_EQ(graph.factors()[0].information, (Eigen::Matrix2d() << 4, 1, 1, 3).finished());
  EXPECT_EQ(graph.factors()[0].measurement, (std::vector<double>{1, 2}));
  // Built in code (no source line to echo), the writer makes the same line.
  PoseGraph built(&registry);
  const double origin[3] = {0, 0, 0}, pose[3] = {1, 2, 0};
  ASSERT_TRUE(built.AddVertex(0, VertexKind::kSE2, origin).ok());
  ASSERT_TRUE(built.AddVertex(1, VertexKind::kSE2, pose).ok());
  Factor factor;
  factor.tag = "EDGE_SEEN_FROM";
  factor.vertices = {0, 1};
  factor.measurement = {1, 2};
  factor.information = (Eigen::Matrix2d() << 4, 1, 1, 3).finished();
  ASSERT_TRUE(built.AddFactor(std::move(factor)).ok());
  std::ostringstream out;
  WriteG2oToStream(built, out);
  EXPECT_EQ(out.str(), text);
}

}  // namespace
}  // namespace cairn
