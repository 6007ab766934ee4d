// Graphs of the built-in variable and factor types solved end to end, the solving half of tests
// whose reading and writing half is in tests/factors/: the committed landmark graphs
// (tests/landmark_test_util.h) read, optimized and written back with chi2 equal to the
// independent evaluation before and after, and from their factor lines alone (the spanning
// tree's guess) to the same optimum, the gauge held on a pose rather than on a lower landmark id
// (landmark_test.cc); repaired information that optimizes (pose_g2o_io_test.cc); priors anchoring
// an edges-only file (prior_g2o_io_test.cc); a plugin's variable type optimized like a built-in
// one (factor_plugin_test.cc). And ComputeChi2 is the factors' cost chi2 the factors' tests
// compute without solvers (testing::CostChi2).
#include <cmath>
#include <sstream>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "builtin_test_util.h"
#include "cairn/core/factor_plugin.h"
#include "cairn/core/graph_io.h"
#include "cairn/core/pose_graph.h"
#include "cairn/core/spanning_tree.h"
#include "cairn/factors/builtin_factors.h"
#include "cairn/factors/point_observation.h"
#include "cairn/solvers/optimizer.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "landmark_test_util.h"
#include "plugins/plugin_test_util.h"

namespace cairn {
namespace {

using testing::BuiltinRegistry;
using ::testing::ElementsAre;
using testing::G2oText;
using ::testing::HasSubstr;
using testing::LandmarkFile;
using testing::ReadFileText;
using ::testing::StartsWith;

class LandmarkGraphTest : public ::testing::TestWithParam<LandmarkFile> {};

TEST_P(LandmarkGraphTest, ReadsOptimizesAndWritesWithIndependentChi2) {
  const LandmarkFile& file = GetParam();
  PoseGraph graph(&BuiltinRegistry());
  ASSERT_TRUE(testing::ReadLandmarkFile(file, &graph));

  double chi2 = 0.0;
  ASSERT_TRUE(ComputeChi2(graph, &chi2).ok());
  const double independent = testing::IndependentChi2(graph);
  EXPECT_NEAR(chi2, independent, 1e-9 * independent);
  EXPECT_GT(chi2, 100.0);  // the landmarks start 0.2-0.4 m off

  OptimizerSummary summary;
  const Status optimized = Optimize(&graph, OptimizerOptions(), &summary);
  ASSERT_TRUE(optimized.ok()) << optimized.ToString();
  EXPECT_TRUE(summary.converged) << summary.termination;
  EXPECT_EQ(summary.vertices, file.poses + file.points);
  EXPECT_EQ(summary.components, 1);
  EXPECT_THAT(summary.constant_vertices, ElementsAre(0));  // pose 0 (FIX'd or the gauge)
  EXPECT_NEAR(summary.initial_chi2, chi2, 1e-9 * chi2);
  EXPECT_LT(summary.final_chi2, 0.1 * summary.initial_chi2);
  const double final_independent = testing::IndependentChi2(graph);
  EXPECT_NEAR(summary.final_chi2, final_independent, 1e-9 * final_independent);
  // The landmarks come back to their true places. landmarks_se3.g2o (make_landmarks_se3.cc): the
  // largest posterior sigma of a landmark (along any axis, marginal at the optimum, pose 0 held)
  // is 2.3 cm (53, across the ring from pose 0, and 54, seen from 3 poses only), so 0.1 m is over
  // 4 sigma: a draw of its noise exceeds it with probability about 0.1%. landmarks_se2.g2o (no
  // generator): 4.8 cm (landmark 102), so 0.1 m is about 2 sigma, met by this file's draw.
  for (const auto& [id, position] : file.truth) {
    const double* x = graph.FindVertex(id)->estimate.data();
    const Eigen::Vector3d estimated(x[0], x[1], file.pose_tag == kVertexSE2Tag ? 0.0 : x[2]);
    EXPECT_LT((estimated - position).norm(), 0.1) << "landmark " << id;
  }

  // Written and read back: the same estimates to the bit, the same chi2, and a second write
  // gives the same text (factor lines verbatim, vertex lines from the estimates).
  std::ostringstream written;
  WriteG2oToStream(graph, written);
  PoseGraph again(&BuiltinRegistry());
  ASSERT_TRUE(testing::ReadsInto(written.str(), &again));
  ASSERT_EQ(again.vertices().size(), graph.vertices().size());
  for (size_t i = 0; i < graph.vertices().size(); ++i) {
    EXPECT_EQ(again.vertices()[i].tag, graph.vertices()[i].tag);
    EXPECT_EQ(again.vertices()[i].estimate, graph.vertices()[i].estimate) << graph.vertices()[i].id;
    EXPECT_EQ(again.vertices()[i].fixed, graph.vertices()[i].fixed);
  }
  double chi2_again = 0.0;
  ASSERT_TRUE(ComputeChi2(again, &chi2_again).ok());
  // The same estimates to the bit; Ceres' final cost sums the residuals in its own order, so
  // the two agree to rounding (as in the solvers' tests), not always to the last bit.
  EXPECT_DOUBLE_EQ(chi2_again, summary.final_chi2);
  std::ostringstream rewritten;
  WriteG2oToStream(again, rewritten);
  EXPECT_EQ(rewritten.str(), written.str());
  for (const Factor& factor : graph.factors()) {
    EXPECT_THAT(written.str(), HasSubstr(factor.source_text + "\n"));
  }
  // g2o needs the offset parameter before an EDGE_SE3_TRACKXYZ: the writer puts it first.
  if (file.observation_tag == kPointObservationSE3Tag) {
    EXPECT_EQ(written.str().rfind("PARAMS_SE3OFFSET 0 0 0 0 0 0 0 1\n", 0), 0u);
  } else {
    EXPECT_EQ(written.str().find("PARAMS_SE3OFFSET"), std::string::npos);
  }
}

INSTANTIATE_TEST_SUITE_P(Files, LandmarkGraphTest, ::testing::ValuesIn(testing::LandmarkFiles()),
                         testing::LandmarkFileName);

// landmarks_se2.g2o's factor lines alone (vertices placed by the spanning tree): the optimizer
// reaches the same optimum as from the file's own guess.
TEST(LandmarkSpanningTreeTest, EdgesOnlyFileOptimizesToTheFilesOptimum) {
  PoseGraph graph(&BuiltinRegistry());
  EXPECT_TRUE(testing::ReadTextOrFail(testing::EdgeLinesOf("landmarks_se2.g2o"), &graph)
                  .vertices_from_factors);
  ASSERT_EQ(graph.vertices().size(), 17u);
  OptimizerSummary summary;
  ASSERT_TRUE(Optimize(&graph, OptimizerOptions(), &summary).ok());
  PoseGraph from_file(&BuiltinRegistry());
  ASSERT_TRUE(ReadGraph(testing::TestGraphPath("landmarks_se2.g2o"), GraphFormat::kAuto,
                        ReadOptions(), &from_file, nullptr)
                  .ok());
  OptimizerSummary file_summary;
  ASSERT_TRUE(Optimize(&from_file, OptimizerOptions(), &file_summary).ok());
  EXPECT_NEAR(summary.final_chi2, file_summary.final_chi2, 1e-6 * file_summary.final_chi2);
}

// Landmark 0 has the lowest id, but the optimizer's gauge is pose 1 (holding the point would
// leave the rotation free); the guess is the spanning tree's, rooted at that pose
// (tests/factors/landmark_test.cc).
TEST(LandmarkSpanningTreeTest, OptimizerHoldsThePoseNotALowerLandmarkId) {
  PoseGraph graph(&BuiltinRegistry());
  ASSERT_TRUE(testing::ReadsInto(testing::kLandmarkWithTheLowestId, &graph));
  ASSERT_TRUE(InitializeFromSpanningTree(&graph).ok());
  OptimizerSummary summary;
  ASSERT_TRUE(Optimize(&graph, OptimizerOptions(), &summary).ok());
  EXPECT_THAT(summary.constant_vertices, ElementsAre(1));
}

// Information repaired on reading (tests/factors/pose_g2o_io_test.cc) optimizes, and the written
// graph reads back without repair.
TEST(G2oRepairInformationTest, ProjectsIndefiniteInformationAndOptimizes) {
  const std::string text =
      "VERTEX_SE2 0 0 0 0\nVERTEX_SE2 1 1 0 0\n"
      "VERTEX_SE2 2 2 0.3 0.1\n"
      "EDGE_SE2 0 1 1 0 0 100 0 0 -5 0 100\n"  // indefinite
      "EDGE_SE2 1 2 1 0.1 0.1 100 0 0 100 0 400\n"
      "EDGE_SE2 0 2 2 0.2 0.05 50 1 0 50 0 0\n";  // semidefinite
  ReadOptions options;
  options.repair_information = true;
  PoseGraph graph(&BuiltinRegistry());
  EXPECT_EQ(testing::ReadTextOrFail(text, &graph, options).repaired_information, 2);
  ASSERT_EQ(graph.factors().size(), 3u);

  OptimizerSummary summary;
  const Status optimized = Optimize(&graph, OptimizerOptions(), &summary);
  ASSERT_TRUE(optimized.ok()) << optimized.ToString();
  EXPECT_TRUE(std::isfinite(summary.final_chi2));
  EXPECT_LE(summary.final_chi2, summary.initial_chi2);

  // Written out, the repaired matrices are what the file says: it reads without repair.
  PoseGraph again(&BuiltinRegistry());
  ASSERT_TRUE(testing::ReadsInto(G2oText(graph), &again));
  EXPECT_EQ(again.factors()[0].information, graph.factors()[0].information);
}

TEST(PriorG2oIoTest, PriorsAnchorAnEdgesOnlyFile) {
  // No VERTEX lines: vertices come from the factors (the prior's SE2 kind included).
  PoseGraph graph(&BuiltinRegistry());
  ReadReport report;
  ASSERT_TRUE(
      testing::ReadsInto("EDGE_SE2 0 1 1 0 0 1 0 0 1 0 1\n"
                         "EDGE_PRIOR_SE2 1 5 5 0 1 0 0 1 0 1\n",
                         &graph, &report));
  EXPECT_TRUE(report.vertices_from_factors);
  ASSERT_EQ(graph.vertices().size(), 2u);
  OptimizerSummary summary;
  ASSERT_TRUE(Optimize(&graph, OptimizerOptions(), &summary).ok());
  EXPECT_TRUE(summary.constant_vertices.empty());
  EXPECT_NEAR(graph.FindVertex(1)->estimate[0], 5.0, 1e-6);
  EXPECT_NEAR(graph.FindVertex(0)->estimate[0], 4.0, 1e-6);
}

// ComputeChi2 and ComputeFactorChi2s give what testing::CostChi2 sums (the factors' tests use it
// in their place), on graphs of every built-in factor type but the loop cycle.
TEST(ComputeChi2Test, IsTheFactorsCostChi2) {
  std::vector<std::string> texts;
  for (const LandmarkFile& file : testing::LandmarkFiles())
    texts.push_back(ReadFileText(testing::TestGraphPath(file.name)));
  texts.push_back(testing::kPriorLinesAsG2oWrites);
  for (const std::string& text : texts) {
    PoseGraph graph(&BuiltinRegistry());
    ASSERT_TRUE(testing::ReadsInto(text, &graph));
    double chi2 = -1.0;
    ASSERT_TRUE(ComputeChi2(graph, &chi2).ok());
    EXPECT_GT(chi2, 0.0);
    EXPECT_DOUBLE_EQ(chi2, testing::CostChi2(graph));
    std::vector<double> each;
    ASSERT_TRUE(ComputeFactorChi2s(graph, &each).ok());
    EXPECT_EQ(each.size(), graph.factors().size());
  }
}

#ifdef CAIRN_TEST_PLUGIN_DIR

// A registry with the built-ins, then the plugins.
using FactorPluginTest = testing::PluginLoadTestOn<RegisterBuiltinFactors>;

// The test plugin's variable type and its prior (tests/factors/factor_plugin_test.cc: registered,
// read and written) optimize and write like built-in ones.
TEST_F(FactorPluginTest, PluginVariableOptimizesAndWrites) {
  const Status status = LoadFactorPlugin(testing::PluginPath("variable_plugin"), &registry_);
  ASSERT_TRUE(status.ok()) << status.ToString();
  PoseGraph graph(&registry_);
  ASSERT_TRUE(testing::ReadsInto("VERTEX_TEST_X 4 5\nTEST_X_PRIOR 4 2 4\n", &graph));
  OptimizerSummary summary;
  ASSERT_TRUE(Optimize(&graph, OptimizerOptions(), &summary).ok());
  EXPECT_NEAR(graph.FindVertex(4)->estimate[0], 2.0, 1e-9);
  EXPECT_NEAR(summary.initial_chi2, 4.0 * 9.0, 1e-12);
  std::ostringstream written;
  WriteG2oToStream(graph, written);
  EXPECT_THAT(written.str(), StartsWith("VERTEX_TEST_X 4 2"));
  EXPECT_THAT(written.str(), HasSubstr("TEST_X_PRIOR 4 2 4\n"));
}

#endif  // CAIRN_TEST_PLUGIN_DIR

}  // namespace
}  // namespace cairn
