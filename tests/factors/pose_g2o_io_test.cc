// g2o files of the built-in poses (VERTEX_SE2 / EDGE_SE2, VERTEX_SE3:QUAT / EDGE_SE3:QUAT) end to
// end: changed SE3 estimates read back bit-identical (the pose's quaternion normalization),
// edges-only chains composed into a zero-chi2 guess, and repaired information that reads back
// (optimized: tests/solvers/builtin_factors_optimize_test.cc). The reader's own rules, on the
// core's test types: tests/core/g2o_io_test.cc.
#include <cmath>
#include <random>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "builtin_test_util.h"
#include "cairn/core/graph_io.h"
#include "cairn/core/information.h"
#include "cairn/core/pose_graph.h"
#include "cairn/core/text_fields.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"

namespace cairn {
namespace {

using testing::BuiltinRegistry;
using testing::G2oText;
using ::testing::HasSubstr;
using testing::Lines;
using testing::ReadText;

constexpr char kSE3Information[] = "100 1 0 0.5 0 0 110 2 0 0.5 0 120 0 0 1 400 3 0 410 4 420";
const char kTwoSE2[] = "VERTEX_SE2 0 0 0 0\nVERTEX_SE2 1 1 0 0\n";

// A changed SE3 estimate is written with shortest exact doubles of its (unit) quaternion, so
// reading it back must give the same bits.
TEST(G2oRoundTripTest, ChangedSE3EstimatesReadBackBitIdentical) {
  std::mt19937 rng(17);
  PoseGraph graph(&BuiltinRegistry());
  for (int i = 0; i < 50; ++i) {
    double estimate[7] = {testing::Uniform(&rng, -100, 100), testing::Uniform(&rng, -100, 100),
                          testing::Uniform(&rng, -100, 100)};
    const Eigen::Quaterniond q = testing::RandomQuaternion(&rng);
    for (int k = 0; k < 4; ++k) estimate[3 + k] = q.coeffs()[k] * testing::Uniform(&rng, 0.5, 2.0);
    ASSERT_TRUE(graph.AddVertex(i, VertexKind::kSE3, estimate).ok());
  }
  const std::string written = G2oText(graph);
  for (const std::string& line : Lines(written)) {
    const std::vector<std::string_view> fields = SplitFields(line);
    ASSERT_EQ(fields.size(), 9u) << line;
    const Vertex* vertex = graph.FindVertex(std::stoll(std::string(fields[1])));
    ASSERT_NE(vertex, nullptr);
    for (int k = 0; k < 7; ++k) EXPECT_EQ(fields[2 + k], FormatDouble(vertex->estimate[k]));
  }
  PoseGraph again(&BuiltinRegistry());
  ASSERT_TRUE(testing::ReadsInto(written, &again));
  ASSERT_EQ(again.vertices().size(), graph.vertices().size());
  int changed = 0;
  std::string example;
  for (size_t i = 0; i < graph.vertices().size(); ++i) {
    const Vertex& before = graph.vertices()[i];
    const Vertex& after = again.vertices()[i];
    for (int k = 0; k < 7; ++k) {
      if (after.estimate[k] == before.estimate[k]) continue;
      if (changed == 0) {
        example = "vertex " + std::to_string(before.id) + " entry " + std::to_string(k) + ": " +
                  FormatDouble(before.estimate[k]) + " written, " +
                  FormatDouble(after.estimate[k]) + " read back";
      }
      ++changed;
      break;
    }
  }
  EXPECT_EQ(changed, 0) << "of 50 vertices; e.g. " << example;
}

TEST(G2oEdgesOnlyTest, SE2ChainGetsVerticesAlongTheSpanningTree) {
  // 2 -> 3 is written backwards (3 2) so the tree also composes inverse measurements.
  const std::string text =
      "EDGE_SE2 0 1 1 0 0.5 100 0 0 100 0 400\n"
      "EDGE_SE2 1 2 1 0.2 -0.3 100 5 0 100 0 400\n"
      "EDGE_SE2 3 2 0.5 -1 2.5 80 0 1 90 2 300\n";
  PoseGraph graph(&BuiltinRegistry());
  EXPECT_TRUE(testing::ReadTextOrFail(text, &graph).vertices_from_factors);
  ASSERT_EQ(graph.vertices().size(), 4u);
  for (const Vertex& vertex : graph.vertices()) EXPECT_EQ(vertex.tag, kVertexSE2Tag);
  EXPECT_THAT(graph.FindVertex(0)->estimate, ::testing::Each(0.0));

  // Composition by hand with Eigen isometries.
  const double z01[3] = {1, 0, 0.5}, z12[3] = {1, 0.2, -0.3}, z32[3] = {0.5, -1, 2.5};
  const Eigen::Isometry2d x1 = testing::Isometry2(z01);
  const Eigen::Isometry2d x2 = x1 * testing::Isometry2(z12);
  const Eigen::Isometry2d x3 = x2 * testing::Isometry2(z32).inverse();
  const Eigen::Isometry2d expected[3] = {x1, x2, x3};
  for (int id = 1; id <= 3; ++id) {
    const Eigen::Isometry2d actual = testing::Isometry2(graph.FindVertex(id)->estimate.data());
    EXPECT_NEAR((actual.matrix() - expected[id - 1].matrix()).norm(), 0.0, 1e-12) << id;
  }
  const double chi2 = testing::CostChi2(graph);
  EXPECT_LT(chi2, 1e-20);
  EXPECT_GE(chi2, 0.0);
}

TEST(G2oEdgesOnlyTest, SE3ChainWithFixRootsAtTheFixedVertex) {
  const std::string info = std::string(" ") + kSE3Information;
  const std::string text = "EDGE_SE3:QUAT 0 1 1 0 0 0 0 0.2 1" + info + "\n" +
                           "EDGE_SE3:QUAT 2 1 0.5 1 -1 0.3 -0.1 0.2 0.9" + info + "\n" +
                           "EDGE_SE3:QUAT 2 3 -1 2 0.5 -0.5 0.5 0.5 0.5" + info + "\n" + "FIX 2\n";
  PoseGraph graph(&BuiltinRegistry());
  EXPECT_TRUE(testing::ReadTextOrFail(text, &graph).vertices_from_factors);
  ASSERT_EQ(graph.vertices().size(), 4u);
  const Vertex* root = graph.FindVertex(2);
  EXPECT_TRUE(root->fixed);
  const double identity[7] = {0, 0, 0, 0, 0, 0, 1};
  for (int k = 0; k < 7; ++k) EXPECT_EQ(root->estimate[k], identity[k]) << k;
  for (const Vertex& vertex : graph.vertices()) {
    EXPECT_EQ(vertex.tag, kVertexSE3Tag);
    EXPECT_NEAR(Eigen::Map<const Eigen::Vector4d>(vertex.estimate.data() + 3).norm(), 1.0, 1e-15);
  }
  EXPECT_LT(testing::CostChi2(graph), 1e-20);
  EXPECT_NEAR(testing::IndependentChi2(graph), 0.0, 1e-20);
}

TEST(G2oRepairInformationTest, ProjectsIndefiniteInformationThatReadsBack) {
  const std::string text = std::string(kTwoSE2) +
                           "VERTEX_SE2 2 2 0.3 0.1\n"
                           "EDGE_SE2 0 1 1 0 0 100 0 0 -5 0 100\n"  // indefinite
                           "EDGE_SE2 1 2 1 0.1 0.1 100 0 0 100 0 400\n"
                           "EDGE_SE2 0 2 2 0.2 0.05 50 1 0 50 0 0\n";  // semidefinite
  PoseGraph strict(&BuiltinRegistry());
  const Status rejected =
      ReadText(text, &strict, nullptr, ReadOptions(), GraphFormat::kG2o, "r.g2o");
  ASSERT_FALSE(rejected.ok());
  EXPECT_THAT(rejected.message(), HasSubstr("r.g2o:4: EDGE_SE2"));

  ReadOptions options;
  options.repair_information = true;
  PoseGraph graph(&BuiltinRegistry());
  EXPECT_EQ(testing::ReadTextOrFail(text, &graph, options).repaired_information, 2);
  ASSERT_EQ(graph.factors().size(), 3u);
  for (const Factor& factor : graph.factors()) {
    const Status valid = ValidateInformation(factor.information, 3);
    EXPECT_TRUE(valid.ok()) << valid.ToString();
    EXPECT_TRUE(factor.information.llt().info() == Eigen::Success);
  }
  // The positive-definite one is untouched; the repaired one keeps its positive eigenvalues.
  Eigen::Matrix3d untouched;
  untouched << 100, 0, 0, 0, 100, 0, 0, 0, 400;
  EXPECT_EQ(graph.factors()[1].information, Eigen::MatrixXd(untouched));
  EXPECT_NEAR(graph.factors()[0].information(0, 0), 100.0, 1e-9);
  EXPECT_NEAR(graph.factors()[0].information(2, 2), 100.0, 1e-9);
  EXPECT_GT(graph.factors()[0].information(1, 1), 0.0);
  EXPECT_LT(graph.factors()[0].information(1, 1), 1e-3);

  // Written out, the repaired matrices are what the file says: it reads without repair.
  PoseGraph again(&BuiltinRegistry());
  ASSERT_TRUE(testing::ReadsInto(G2oText(graph), &again));
  EXPECT_EQ(again.factors()[0].information, graph.factors()[0].information);
}

}  // namespace
}  // namespace cairn
