// Absolute priors in g2o files: write-read round trip per tag (EDGE_PRIOR_SE2,
// EDGE_PRIOR_SE2_XY, EDGE_SE3_PRIOR, EDGE_SE3_XYZ_PRIOR), g2o's own line layouts (the SE3 ones
// with an offset parameter id and a PARAMS_SE3OFFSET line) read with the chi2 of g2o's error,
// and file:line errors for what cairn does not support. Priors anchoring an optimized edges-only
// file: tests/solvers/builtin_factors_optimize_test.cc.
#include <map>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "builtin_test_util.h"
#include "cairn/core/graph_io.h"
#include "cairn/core/pose.h"
#include "cairn/core/pose_graph.h"
#include "cairn/core/text_fields.h"
#include "cairn/factors/pose_prior.h"
#include "cairn/factors/position_prior.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"

namespace cairn {
namespace {

using testing::BuiltinRegistry;
using testing::G2oText;
using ::testing::HasSubstr;
using ::testing::Not;
using testing::RandomQuaternion;
using testing::ReadText;
using ::testing::StartsWith;
using testing::Uniform;

// An SE2 and an SE3 chain (ids 0-2 and 10-12) with random estimates and two priors of each tag.
PoseGraph RandomGraphWithPriors(std::mt19937* rng) {
  PoseGraph graph(&BuiltinRegistry());
  for (VertexId id = 0; id < 3; ++id) {
    const double x[3] = {Uniform(rng, -9, 9), Uniform(rng, -9, 9), Uniform(rng, -3, 3)};
    EXPECT_TRUE(graph.AddVertex(id, VertexKind::kSE2, x).ok());
  }
  for (VertexId id = 10; id < 13; ++id) {
    double x[7];
    SE3(Eigen::Vector3d(Uniform(rng, -9, 9), Uniform(rng, -9, 9), Uniform(rng, -9, 9)),
        RandomQuaternion(rng))
        .ToArray(x);
    EXPECT_TRUE(graph.AddVertex(id, VertexKind::kSE3, x).ok());
  }
  for (const char* tag :
       {kPosePriorSE2Tag, kPositionPriorSE2Tag, kPosePriorSE3Tag, kPositionPriorSE3Tag}) {
    const FactorType& type = *BuiltinRegistry().Find(tag);
    for (VertexId id : {1, 2}) {
      Factor factor;
      factor.tag = tag;
      factor.vertices = {type.vertex_types[0] == kVertexSE2Tag ? id : id + 10};
      factor.measurement.resize(type.measurement_size);
      for (double& v : factor.measurement) v = Uniform(rng, -3, 3);
      factor.information = testing::RandomInformation(type.error_size, rng, 7.0);
      const Status status = graph.AddFactor(factor);
      EXPECT_TRUE(status.ok()) << status.ToString();
    }
  }
  return graph;
}

TEST(PriorG2oIoTest, WriteReadRoundTripPerTag) {
  std::mt19937 rng(61);
  for (int trial = 0; trial < 5; ++trial) {
    const PoseGraph graph = RandomGraphWithPriors(&rng);
    ASSERT_EQ(graph.factors().size(), 8u);
    const std::string text = G2oText(graph);
    PoseGraph read(&BuiltinRegistry());
    const Status status = ReadText(text, &read);
    ASSERT_TRUE(status.ok()) << status.ToString() << "\n" << text;
    ASSERT_EQ(read.factors().size(), graph.factors().size());
    for (size_t f = 0; f < graph.factors().size(); ++f) {
      const Factor& a = graph.factors()[f];
      const Factor& b = read.factors()[f];
      SCOPED_TRACE(a.tag);
      EXPECT_EQ(b.tag, a.tag);
      EXPECT_EQ(b.vertices, a.vertices);
      EXPECT_EQ(b.measurement, a.measurement);  // shortest round-tripping numbers: exact
      EXPECT_EQ(b.information, a.information);
    }
    const double chi2 = testing::CostChi2(graph), chi2_read = testing::CostChi2(read);
    EXPECT_EQ(chi2_read, chi2);
    EXPECT_GT(chi2, 0.0);
    EXPECT_EQ(G2oText(read), text);  // and the read lines come back verbatim
  }
}

TEST(PriorG2oIoTest, WritesG2oLayoutsWithTheIdentityOffsetFirst) {
  std::mt19937 rng(62);
  const std::string text = G2oText(RandomGraphWithPriors(&rng));
  EXPECT_THAT(text, StartsWith("PARAMS_SE3OFFSET 0 0 0 0 0 0 0 1\n"));
  std::istringstream lines(text);
  std::string line;
  int priors = 0;
  while (std::getline(lines, line)) {
    const std::vector<std::string_view> fields = SplitFields(line);
    const std::string tag(fields[0]);
    // Tag, vertex id, [offset id 0,] measurement, upper triangle of the information.
    const std::map<std::string, size_t> sizes = {{"EDGE_PRIOR_SE2", 1 + 1 + 3 + 6},
                                                 {"EDGE_PRIOR_SE2_XY", 1 + 1 + 2 + 3},
                                                 {"EDGE_SE3_PRIOR", 1 + 2 + 7 + 21},
                                                 {"EDGE_SE3_XYZ_PRIOR", 1 + 2 + 3 + 6}};
    const auto it = sizes.find(tag);
    if (it == sizes.end()) continue;
    ++priors;
    EXPECT_EQ(fields.size(), it->second) << line;
    if (tag.rfind("EDGE_SE3", 0) == 0) {
      EXPECT_EQ(fields[2], "0") << line;
    }
  }
  EXPECT_EQ(priors, 8);

  // No SE3 prior, no offset line.
  PoseGraph planar(&BuiltinRegistry());
  ASSERT_TRUE(testing::ReadsInto("VERTEX_SE2 0 1 2 0.5\nEDGE_PRIOR_SE2_XY 0 1 2 1 0 1\n", &planar));
  EXPECT_THAT(G2oText(planar), Not(HasSubstr("PARAMS_SE3OFFSET")));
}

// Lines as g2o writes them; chi2 from g2o's errors computed by hand.
TEST(PriorG2oIoTest, ReadsG2oLinesWithG2oChi2) {
  const std::string text = testing::kPriorLinesAsG2oWrites;
  PoseGraph graph(&BuiltinRegistry());
  ASSERT_TRUE(testing::ReadsInto(text, &graph));
  ASSERT_EQ(graph.factors().size(), 4u);
  EXPECT_EQ(graph.factors()[2].measurement, (std::vector<double>{1, 2, 2, 0, 0, 0, 1}));
  // EDGE_PRIOR_SE2: Z = (1, 2, -3): e = [R(-3)^T (0.5, 0), wrap(0.25 + 3)].
  const double ct = std::cos(-3.0), st = std::sin(-3.0);
  const Eigen::Vector3d e1(ct * 0.5, -st * 0.5, 3.25 - 2 * M_PI);
  const double chi2_1 = 4 * e1[0] * e1[0] + 9 * e1[1] * e1[1] + 16 * e1[2] * e1[2];
  // EDGE_PRIOR_SE2_XY: z = (1, 1), upper triangle (2, 0.5, 3): e = (1.5, 2) - z.
  const Eigen::Vector2d e2(0.5, 1.0);
  Eigen::Matrix2d o2;
  o2 << 2, 0.5, 0.5, 3;
  const double chi2_2 = e2.dot(o2 * e2);
  // EDGE_SE3_PRIOR: Z = (1 2 2, identity): e = [0 0 1, q.vec] with q = (0 0 0.6 0.8).
  const double chi2_3 = 1.0 + 100 * 0.36;
  // EDGE_SE3_XYZ_PRIOR: z = 0, identity information: e = (1 2 3).
  const double chi2_4 = 14.0;
  EXPECT_NEAR(testing::CostChi2(graph), chi2_1 + chi2_2 + chi2_3 + chi2_4, 1e-12);
}

Status ReadStatus(const std::string& text) {
  PoseGraph graph(&BuiltinRegistry());
  return ReadText(text, &graph);
}

TEST(PriorG2oIoTest, RejectsWhatCairnDoesNotSupportWithFileLine) {
  const std::string se3 = "VERTEX_SE3:QUAT 2 1 2 3 0 0 0 1\n";
  const std::string info21 = " 1 0 0 0 0 0 1 0 0 0 0 1 0 0 0 1 0 0 1 0 1";
  // A non-zero offset id.
  Status status = ReadStatus(se3 + "EDGE_SE3_PRIOR 2 1 1 2 2 0 0 0 1" + info21 + "\n");
  EXPECT_THAT(status.message(),
              HasSubstr("inline.g2o:2: EDGE_SE3_PRIOR: offset id 1 is not supported"));
  status = ReadStatus(se3 + "EDGE_SE3_XYZ_PRIOR 2 3 1 2 2 1 0 0 1 0 1\n");
  EXPECT_THAT(status.message(), HasSubstr("inline.g2o:2: EDGE_SE3_XYZ_PRIOR: offset id 3"));
  // Offset 0 that is not the identity; another id may be anything.
  status = ReadStatus("PARAMS_SE3OFFSET 0 0.1 0 0 0 0 0 1\n" + se3);
  EXPECT_THAT(status.message(),
              HasSubstr("inline.g2o:1: PARAMS_SE3OFFSET: offset 0 is not the identity"));
  status = ReadStatus("PARAMS_SE3OFFSET 0 0 0 0 0 0.1 0 1\n" + se3);
  EXPECT_THAT(status.message(), HasSubstr("offset 0 is not the identity"));
  EXPECT_TRUE(ReadStatus("PARAMS_SE3OFFSET 0 0 0 0 0 0 0 -2\n" + se3).ok());  // identity, any scale
  EXPECT_TRUE(ReadStatus("PARAMS_SE3OFFSET 4 0.5 0 0 0 0.1 0 1\n" + se3).ok());
  status = ReadStatus("PARAMS_SE3OFFSET 0 0 0 0 0 0 1\n" + se3);
  EXPECT_THAT(status.message(), HasSubstr("inline.g2o:1: PARAMS_SE3OFFSET: expected 8 fields"));
  // Wrong field counts, with the layout spelled out.
  status = ReadStatus(se3 + "EDGE_SE3_PRIOR 2 1 2 2 0 0 0 1" + info21 + "\n");  // no offset id
  EXPECT_THAT(status.message(),
              HasSubstr("inline.g2o:2: EDGE_SE3_PRIOR: expected 30 fields after the tag "
                        "(1 id, 1 offset id, 7 measurement values, 21 information"));
  status = ReadStatus("VERTEX_SE2 0 0 0 0\nEDGE_PRIOR_SE2_XY 0 1 2 1 0\n");
  EXPECT_THAT(status.message(), HasSubstr("inline.g2o:2: EDGE_PRIOR_SE2_XY: expected 6 fields"));
  // A prior on a vertex of the wrong kind, a zero quaternion, an information that is not PD.
  status = ReadStatus(se3 + "EDGE_PRIOR_SE2 2 1 2 0 1 0 0 1 0 1\n");
  EXPECT_THAT(status.message(), HasSubstr("inline.g2o:2: EDGE_PRIOR_SE2 needs an SE2 vertex"));
  status = ReadStatus(se3 + "EDGE_SE3_PRIOR 2 0 1 2 2 0 0 0 0" + info21 + "\n");
  EXPECT_THAT(status.message(),
              HasSubstr("inline.g2o:2: EDGE_SE3_PRIOR: measurement quaternion is zero"));
  status = ReadStatus("VERTEX_SE2 0 0 0 0\nEDGE_PRIOR_SE2_XY 0 1 2 1 2 1\n");
  EXPECT_THAT(
      status.message(),
      HasSubstr("inline.g2o:2: EDGE_PRIOR_SE2_XY: information matrix is not positive definite"));
}

}  // namespace
}  // namespace cairn
