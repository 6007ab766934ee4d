// g2o reading and writing over the core's test types (core_test_util.h): the round trip
// (vertices, estimates, FIX, factors, information, verbatim unchanged lines, shortest exact
// doubles for changed estimates, renormalized quaternions, atomic writes), and every kind of bad
// input. What needs the built-in poses (bit-identical SE3 read-back, edges-only chains, repaired
// information optimized) is in tests/factors/pose_g2o_io_test.cc.
#include <cmath>
#include <fstream>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "cairn/core/graph_io.h"
#include "cairn/core/information.h"
#include "cairn/core/pose_graph.h"
#include "cairn/core/text_fields.h"
#include "core_test_util.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "test_util.h"

namespace cairn {
namespace {

using testing::CoreTestRegistry;
using ::testing::ElementsAre;
using testing::G2oText;
using ::testing::HasSubstr;
using testing::Lines;
using testing::ReadText;
using ::testing::UnorderedElementsAre;

constexpr char kSE3Information[] = "100 1 0 0.5 0 0 110 2 0 0.5 0 120 0 0 1 400 3 0 410 4 420";

// Comments, blank lines, odd spacing and a tab, FIX lines, a non-unit quaternion.
const std::string kRoundTripText = std::string() +
                                   "# cairn round-trip test graph\n"
                                   "VERTEX_SE2 0 0 0 0\n"
                                   "VERTEX_SE2 1 1.0 0.5 0.1\n"
                                   "\n"
                                   "VERTEX_SE2   2\t2.0000 1.0  -0.2\n"
                                   "FIX 0\n"
                                   "EDGE_TEST_SE2 0 1 1 0.5 0.1 100 1 2 100 3 400\n"
                                   "EDGE_TEST_SE2 1 2 1.0 0.5 -0.3 50 0.5 0.25 60 0.125 70\n"
                                   "   # an indented comment\n"
                                   "VERTEX_SE3:QUAT 10 0 0 0 0 0 0 1\n"
                                   "VERTEX_SE3:QUAT 11 1 2 3 0.1 0.2 0.3 0.9\n"
                                   "VERTEX_SE3:QUAT 12 2 2 3 0 0 0.6 0.8\n"
                                   "FIX 12\n"
                                   "EDGE_TEST_SE3 10 11 1 2 3 0.1 0.2 0.3 0.9 " +
                                   kSE3Information +
                                   "\n"
                                   "EDGE_TEST_SE3 11 12 1 0 0 0 0 0.2 1 " +
                                   kSE3Information + "\n";

Eigen::MatrixXd SE3InformationMatrix() {
  std::vector<double> upper;
  std::istringstream in(kSE3Information);
  double value;
  while (in >> value) upper.push_back(value);
  return UpperTriangleToSymmetric(upper.data(), 6);
}

// Same vertices (order, ids, kinds, bit-identical estimates, fixed flags) and factors.
void ExpectSameGraph(const PoseGraph& actual, const PoseGraph& expected) {
  ASSERT_EQ(actual.vertices().size(), expected.vertices().size());
  for (size_t i = 0; i < expected.vertices().size(); ++i) {
    const Vertex& a = actual.vertices()[i];
    const Vertex& e = expected.vertices()[i];
    SCOPED_TRACE("vertex " + std::to_string(e.id));
    EXPECT_EQ(a.id, e.id);
    EXPECT_EQ(a.tag, e.tag);
    EXPECT_EQ(a.fixed, e.fixed);
    const int size = expected.registry().FindVariable(e.tag)->ambient_size;
    for (int k = 0; k < size; ++k) EXPECT_EQ(a.estimate[k], e.estimate[k]) << k;
  }
  ASSERT_EQ(actual.factors().size(), expected.factors().size());
  for (size_t i = 0; i < expected.factors().size(); ++i) {
    const Factor& a = actual.factors()[i];
    const Factor& e = expected.factors()[i];
    SCOPED_TRACE("factor " + std::to_string(i));
    EXPECT_EQ(a.tag, e.tag);
    EXPECT_EQ(a.vertices, e.vertices);
    EXPECT_EQ(a.measurement, e.measurement);
    EXPECT_EQ(a.information, e.information);
  }
}

TEST(G2oReadTest, ReadsVerticesFactorsFixAndInformation) {
  PoseGraph graph(&CoreTestRegistry());
  const ReadReport report = testing::ReadTextOrFail(kRoundTripText, &graph);
  EXPECT_EQ(report.lines, static_cast<int>(Lines(kRoundTripText).size()));
  EXPECT_FALSE(report.vertices_from_factors);
  EXPECT_EQ(report.repaired_information, 0);
  EXPECT_EQ(report.skipped_lines, 0);

  ASSERT_EQ(graph.vertices().size(), 6u);
  const std::vector<VertexId> ids = {0, 1, 2, 10, 11, 12};
  for (size_t i = 0; i < ids.size(); ++i) {
    EXPECT_EQ(graph.vertices()[i].id, ids[i]);
    EXPECT_EQ(graph.VertexIndex(ids[i]), static_cast<int>(i));
    EXPECT_EQ(graph.vertices()[i].tag, i < 3 ? kVertexSE2Tag : kVertexSE3Tag);
    EXPECT_EQ(graph.vertices()[i].fixed, ids[i] == 0 || ids[i] == 12) << ids[i];
  }
  const Vertex* v2 = graph.FindVertex(2);
  ASSERT_NE(v2, nullptr);
  EXPECT_EQ(v2->estimate[0], 2.0);
  EXPECT_EQ(v2->estimate[1], 1.0);
  EXPECT_EQ(v2->estimate[2], -0.2);
  EXPECT_EQ(graph.FindVertex(3), nullptr);

  // Quaternions are renormalized on read, direction kept.
  const Vertex* v11 = graph.FindVertex(11);
  ASSERT_NE(v11, nullptr);
  const Eigen::Vector4d raw(0.1, 0.2, 0.3, 0.9);
  const Eigen::Map<const Eigen::Vector4d> q11(v11->estimate.data() + 3);
  EXPECT_NEAR(q11.norm(), 1.0, 1e-15);
  EXPECT_NEAR((q11 - raw.normalized()).norm(), 0.0, 1e-15);
  EXPECT_EQ(v11->estimate[0], 1.0);
  EXPECT_EQ(v11->estimate[2], 3.0);

  ASSERT_EQ(graph.factors().size(), 4u);
  const Factor& f0 = graph.factors()[0];
  EXPECT_EQ(f0.tag, "EDGE_TEST_SE2");
  EXPECT_THAT(f0.vertices, ElementsAre(0, 1));
  EXPECT_THAT(f0.measurement, ElementsAre(1.0, 0.5, 0.1));
  Eigen::Matrix3d expected_info;
  expected_info << 100, 1, 2, 1, 100, 3, 2, 3, 400;
  EXPECT_EQ(f0.information, Eigen::MatrixXd(expected_info));
  const Factor& f1 = graph.factors()[1];
  expected_info << 50, 0.5, 0.25, 0.5, 60, 0.125, 0.25, 0.125, 70;
  EXPECT_EQ(f1.information, Eigen::MatrixXd(expected_info));
  EXPECT_THAT(f1.measurement, ElementsAre(1.0, 0.5, -0.3));

  const Factor& f2 = graph.factors()[2];
  EXPECT_EQ(f2.tag, "EDGE_TEST_SE3");
  EXPECT_THAT(f2.vertices, ElementsAre(10, 11));
  ASSERT_EQ(f2.measurement.size(), 7u);
  const Eigen::Map<const Eigen::Vector4d> qz(f2.measurement.data() + 3);
  EXPECT_NEAR((qz - raw.normalized()).norm(), 0.0, 1e-15);
  EXPECT_EQ(f2.information, SE3InformationMatrix());
  const Factor& f3 = graph.factors()[3];
  const Eigen::Map<const Eigen::Vector4d> qz3(f3.measurement.data() + 3);
  EXPECT_NEAR((qz3 - Eigen::Vector4d(0, 0, 0.2, 1).normalized()).norm(), 0.0, 1e-15);
}

TEST(G2oReadTest, AcceptsCrLfLineEndingsAndMultiIdFix) {
  PoseGraph graph(&CoreTestRegistry());
  ASSERT_TRUE(
      testing::ReadsInto("VERTEX_SE2 0 0 0 0\r\nVERTEX_SE2 1 1 0 0\r\nFIX 0 1\r\n"
                         "EDGE_TEST_SE2 0 1 1 0 0 1 0 0 1 0 1\r\n",
                         &graph));
  EXPECT_TRUE(graph.FindVertex(0)->fixed);
  EXPECT_TRUE(graph.FindVertex(1)->fixed);
  EXPECT_EQ(graph.factors().size(), 1u);
  EXPECT_THAT(G2oText(graph), ::testing::Not(HasSubstr("\r")));
}

TEST(G2oRoundTripTest, UnchangedLinesComeBackByteForByte) {
  PoseGraph graph(&CoreTestRegistry());
  ASSERT_TRUE(testing::ReadsInto(kRoundTripText, &graph));
  const std::string written = G2oText(graph);
  const std::vector<std::string> out_lines = Lines(written);
  // Every vertex and factor line, with its spacing, tab and number spelling, verbatim.
  for (const std::string& line : Lines(kRoundTripText)) {
    const std::vector<std::string_view> fields = SplitFields(line);
    if (fields.empty() || fields[0].front() == '#') continue;
    EXPECT_THAT(out_lines, ::testing::Contains(line));
  }
  EXPECT_THAT(out_lines, ::testing::Contains("FIX 0"));
  EXPECT_THAT(out_lines, ::testing::Contains("FIX 12"));
  EXPECT_EQ(out_lines.size(), 12u);  // 6 vertices, 2 FIX, 4 factors; comments dropped

  PoseGraph again(&CoreTestRegistry());
  const Status status = ReadText(written, &again);
  ASSERT_TRUE(status.ok()) << status.ToString() << "\n" << written;
  ExpectSameGraph(again, graph);
  EXPECT_EQ(G2oText(again), written);
}

TEST(G2oRoundTripTest, ChangedEstimatesAreWrittenAsShortestExactDoubles) {
  PoseGraph graph(&CoreTestRegistry());
  ASSERT_TRUE(testing::ReadsInto(kRoundTripText, &graph));
  const double se2[3] = {0.1 + 0.2, 1.0 / 3.0, -0.7};
  ASSERT_TRUE(graph.SetEstimate(1, se2).ok());
  const std::string written = G2oText(graph);
  EXPECT_THAT(Lines(written),
              ::testing::Contains("VERTEX_SE2 1 0.30000000000000004 0.3333333333333333 -0.7"));
  // The unchanged neighbours are still verbatim.
  EXPECT_THAT(Lines(written), ::testing::Contains("VERTEX_SE2   2\t2.0000 1.0  -0.2"));

  PoseGraph again(&CoreTestRegistry());
  ASSERT_TRUE(testing::ReadsInto(written, &again));
  ExpectSameGraph(again, graph);
}

TEST(G2oRoundTripTest, WriteG2oIsAtomicAndReadable) {
  testing::ScratchDir dir;
  PoseGraph graph(&CoreTestRegistry());
  ASSERT_TRUE(testing::ReadsInto(kRoundTripText, &graph));
  const std::string path = dir.File("graph.g2o");
  Status status = WriteG2o(graph, path);
  ASSERT_TRUE(status.ok()) << status.ToString();
  EXPECT_THAT(dir.List(), ElementsAre("graph.g2o"));

  PoseGraph again(&CoreTestRegistry());
  status = ReadGraph(path, GraphFormat::kAuto, ReadOptions(), &again, nullptr);
  ASSERT_TRUE(status.ok()) << status.ToString();
  ExpectSameGraph(again, graph);

  // Overwriting an existing file also leaves nothing else behind.
  const double moved[3] = {5, 6, 0.5};
  ASSERT_TRUE(again.SetEstimate(2, moved).ok());
  ASSERT_TRUE(WriteG2o(again, path).ok());
  EXPECT_THAT(dir.List(), ElementsAre("graph.g2o"));
  PoseGraph third(&CoreTestRegistry());
  ASSERT_TRUE(ReadGraph(path, GraphFormat::kG2o, ReadOptions(), &third, nullptr).ok());
  EXPECT_EQ(third.FindVertex(2)->estimate[0], 5.0);

  status = WriteG2o(graph, dir.File("no/such/dir/graph.g2o"));
  EXPECT_FALSE(status.ok());
  EXPECT_THAT(dir.List(), ElementsAre("graph.g2o"));
}

// ---------------------------------------------------------------------------------------------
// Bad input: a Status naming "file:line: TAG", nothing half-read, no crash.

struct BadInput {
  std::string name;
  std::string text;
  int line;
  std::string tag;
  std::string why;  // a piece of the message
};

void PrintTo(const BadInput& input, std::ostream* os) { *os << input.name; }

const char kTwoSE2[] = "VERTEX_SE2 0 0 0 0\nVERTEX_SE2 1 1 0 0\n";
const char kTwoSE3[] = "VERTEX_SE3:QUAT 10 0 0 0 0 0 0 1\nVERTEX_SE3:QUAT 11 1 0 0 0 0 0 1\n";

std::vector<BadInput> BadInputs() {
  const std::string se2 = kTwoSE2;
  const std::string se3 = kTwoSE3;
  const std::string good_edge = "EDGE_TEST_SE2 0 1 1 0 0 1 0 0 1 0 1\n";
  const std::string info6 = std::string(" ") + kSE3Information;
  return {
      {"VertexTooFewFields", se2 + "VERTEX_SE2 2 1 0\n", 3, "VERTEX_SE2", "expected 4 fields"},
      {"VertexTooManyFields", se2 + "VERTEX_SE2 2 1 0 0 0\n", 3, "VERTEX_SE2", "expected"},
      {"SE3VertexTooFewFields", "VERTEX_SE3:QUAT 0 0 0 0 0 0 1\n", 1, "VERTEX_SE3:QUAT",
       "expected"},
      {"EdgeTooManyFields", se2 + "EDGE_TEST_SE2 0 1 1 0 0 1 0 0 1 0 1 7\n", 3, "EDGE_TEST_SE2",
       "expected"},
      {"EdgeTooFewFields", se2 + good_edge + "EDGE_TEST_SE2 0 1 1 0 0 1 0 0 1 0\n", 4,
       "EDGE_TEST_SE2", "expected"},
      {"SE3EdgeTooFewFields", se3 + "EDGE_TEST_SE3 10 11 1 0 0 0 0 0 1 1 0 0\n", 3, "EDGE_TEST_SE3",
       "expected"},
      {"VertexNotANumber", se2 + "VERTEX_SE2 2 1 abc 0\n", 3, "VERTEX_SE2", "not a number: 'abc'"},
      {"EdgeInformationNotANumber", se2 + "EDGE_TEST_SE2 0 1 1 0 0 1 0 0 x 0 1\n", 3,
       "EDGE_TEST_SE2", "not a number: 'x'"},
      {"NumberWithTrailingJunk", se2 + "EDGE_TEST_SE2 0 1 1 0 0.5rad 1 0 0 1 0 1\n", 3,
       "EDGE_TEST_SE2", "0.5rad"},
      {"VertexIdNotAnInteger", se2 + "VERTEX_SE2 2.5 1 0 0\n", 3, "VERTEX_SE2", "not a vertex id"},
      {"EdgeIdNotAnInteger", se2 + "EDGE_TEST_SE2 0 one 1 0 0 1 0 0 1 0 1\n", 3, "EDGE_TEST_SE2",
       "not a vertex id: 'one'"},
      {"VertexNaN", se2 + "VERTEX_SE2 2 nan 0 0\n", 3, "VERTEX_SE2", "non-finite"},
      {"EdgeMeasurementNaN", se2 + "EDGE_TEST_SE2 0 1 1 NaN 0 1 0 0 1 0 1\n", 3, "EDGE_TEST_SE2",
       "non-finite"},
      {"SE3VertexNaN", "VERTEX_SE3:QUAT 0 0 0 0 0 0 nan 1\n", 1, "VERTEX_SE3:QUAT", "non-finite"},
      {"VertexInf", se2 + "VERTEX_SE2 2 inf 0 0\n", 3, "VERTEX_SE2", "non-finite"},
      {"EdgeInformationMinusInf", se2 + "EDGE_TEST_SE2 0 1 1 0 0 1 0 0 -inf 0 1\n", 3,
       "EDGE_TEST_SE2", "non-finite"},
      {"NumberOutOfRange", se2 + "EDGE_TEST_SE2 0 1 1e999 0 0 1 0 0 1 0 1\n", 3, "EDGE_TEST_SE2",
       "out of range"},
      {"InformationIndefinite", se2 + "EDGE_TEST_SE2 0 1 1 0 0 1 2 1 1 0 1\n", 3, "EDGE_TEST_SE2",
       "not positive definite"},
      {"InformationEntryOverflows", se2 + "EDGE_TEST_SE2 0 1 1 0 0 1.7e308 0 0 1.7e308 0 1.7e308\n",
       3, "EDGE_TEST_SE2", "above 1e+100 (chi2 would overflow)"},
      {"InformationZero", se2 + good_edge + "EDGE_TEST_SE2 1 0 1 0 0 0 0 0 0 0 0\n", 4,
       "EDGE_TEST_SE2", "not positive definite"},
      {"InformationNegativeDiagonal", se2 + "EDGE_TEST_SE2 0 1 1 0 0 1 0 0 1 0 -1\n", 3,
       "EDGE_TEST_SE2", "not positive definite"},
      {"SE3InformationIndefinite",
       se3 + "EDGE_TEST_SE3 10 11 1 0 0 0 0 0 1 1 0 0 0 0 0 1 0 0 0 0 1 0 0 0 -1 0 0 1 0 1\n", 3,
       "EDGE_TEST_SE3", "not positive definite"},
      {"VertexZeroQuaternion", se3 + "VERTEX_SE3:QUAT 12 1 2 3 0 0 0 0\n", 3, "VERTEX_SE3:QUAT",
       "quaternion is zero"},
      {"EdgeZeroQuaternion", se3 + "EDGE_TEST_SE3 10 11 1 0 0 0 0 0 0" + info6 + "\n", 3,
       "EDGE_TEST_SE3", "quaternion is zero"},
      {"DuplicateVertexId", se2 + "VERTEX_SE2 1 5 5 0.5\n", 3, "VERTEX_SE2",
       "duplicate vertex id 1"},
      {"DuplicateVertexIdAcrossKinds", se2 + "VERTEX_SE3:QUAT 0 0 0 0 0 0 0 1\n", 3,
       "VERTEX_SE3:QUAT", "duplicate vertex id 0"},
      {"EdgeToMissingVertex", se2 + good_edge + "EDGE_TEST_SE2 1 9 1 0 0 1 0 0 1 0 1\n", 4,
       "EDGE_TEST_SE2", "missing vertex 9"},
      {"SE3EdgeOnSE2Vertices", se2 + "EDGE_TEST_SE3 0 1 1 0 0 0 0 0 1" + info6 + "\n", 3,
       "EDGE_TEST_SE3", "needs an SE3 vertex"},
      {"SE2EdgeOnSE3Vertices", se3 + "EDGE_TEST_SE2 10 11 1 0 0 1 0 0 1 0 1\n", 3, "EDGE_TEST_SE2",
       "needs an SE2 vertex"},
      {"SelfLoop", se2 + "EDGE_TEST_SE2 1 1 0 0 0 1 0 0 1 0 1\n", 3, "EDGE_TEST_SE2", "self-loop"},
      {"UnknownTag", se2 + good_edge + "VERTEX_XYZ 3 1 2 3\n", 4, "VERTEX_XYZ", "unknown tag"},
      {"UnknownTagBeforeVertices", "ROBOTLASER1 0 1 2\n" + se2, 1, "ROBOTLASER1", "unknown tag"},
      {"FixOfMissingVertex", se2 + good_edge + "FIX 7\n", 4, "FIX", "no vertex 7"},
      {"FixWithoutId", se2 + "FIX\n", 3, "FIX", "no vertex id"},
      {"FixOfNonId", se2 + "FIX zero\n", 3, "FIX", "not a vertex id"},
      {"EdgesOnlyWithFixOfMissingVertex", good_edge + "FIX 5\n", 2, "FIX", "no vertex 5"},
      {"EdgesOnlyWrongKinds", good_edge + "EDGE_TEST_SE3 1 2 1 0 0 0 0 0 1" + info6 + "\n", 2,
       "EDGE_TEST_SE3", "needs an SE3 vertex"},
  };
}

class G2oBadInputTest : public ::testing::TestWithParam<BadInput> {};

TEST_P(G2oBadInputTest, FailsWithFileLineAndTagAndLeavesGraphEmpty) {
  const BadInput& input = GetParam();
  testing::ExpectReadFails(CoreTestRegistry(), input.text,
                           "bad.g2o:" + std::to_string(input.line) + ": " + input.tag, input.why);
}

// A tag from the file is escaped in the message's location: a terminal escape in a tag does not
// reach stderr raw, and a megabyte tag is cut.
TEST(G2oIoTest, MessageLocationEscapesTheFilesTag) {
  testing::ExpectReadFails(CoreTestRegistry(), "VERTEX\x1b[2J 0 0 0 0\n",
                           "bad.g2o:1: VERTEX\\x1b[2J", "unknown tag");
  PoseGraph graph(&CoreTestRegistry());
  const Status status = testing::ReadText(std::string(1 << 20, 'T') + " 1 2\n", &graph);
  ASSERT_FALSE(status.ok());
  EXPECT_LT(status.message().size(), 300u);
  EXPECT_THAT(status.message(), HasSubstr("...(1048576 bytes): unknown tag"));
}

INSTANTIATE_TEST_SUITE_P(AllCases, G2oBadInputTest, ::testing::ValuesIn(BadInputs()),
                         [](const ::testing::TestParamInfo<BadInput>& info) {
                           return info.param.name;
                         });

TEST(G2oBadFileTest, EmptyFilesAreErrors) {
  for (const std::string text : {"", "\n\n  \n", "# only\n# comments\n\n   # here\n"}) {
    PoseGraph graph(&CoreTestRegistry());
    const Status status =
        ReadText(text, &graph, nullptr, ReadOptions(), GraphFormat::kG2o, "empty.g2o");
    ASSERT_FALSE(status.ok()) << "'" << text << "'";
    EXPECT_THAT(status.message(), HasSubstr("empty.g2o"));
    EXPECT_THAT(status.message(), HasSubstr("empty"));
    EXPECT_TRUE(graph.vertices().empty());
  }
}

TEST(G2oBadFileTest, ReadGraphNamesThePathAndLine) {
  testing::ScratchDir dir;
  const std::string path = dir.File("broken.g2o");
  {
    std::ofstream out(path);
    out << kTwoSE2 << "EDGE_TEST_SE2 0 1 1 0 0 1 0 0 1 0\n";
  }
  PoseGraph graph(&CoreTestRegistry());
  const Status status = ReadGraph(path, GraphFormat::kAuto, ReadOptions(), &graph, nullptr);
  ASSERT_FALSE(status.ok());
  EXPECT_THAT(status.message(), HasSubstr(path + ":3: EDGE_TEST_SE2"));
  EXPECT_TRUE(graph.vertices().empty());
}

TEST(G2oSkipUnknownTagsTest, SkipsAndCountsUnknownLines) {
  const std::string text = std::string(kTwoSE2) +
                           "VERTEX_XYZ 3 1 2 3\n"
                           "EDGE_TEST_SE2 0 1 1 0 0 1 0 0 1 0 1\n"
                           "ROBOTLASER1 0 1 2 3\n"
                           "VERTEX_XYZ 4 1 2 3\n";
  ReadOptions options;
  options.skip_unknown_tags = true;
  PoseGraph graph(&CoreTestRegistry());
  const ReadReport report = testing::ReadTextOrFail(text, &graph, options);
  EXPECT_EQ(report.skipped_lines, 3);
  EXPECT_THAT(report.skipped_tags, UnorderedElementsAre("VERTEX_XYZ", "ROBOTLASER1"));
  EXPECT_EQ(graph.vertices().size(), 2u);
  EXPECT_EQ(graph.factors().size(), 1u);

  // The same file without the option is an error.
  PoseGraph strict(&CoreTestRegistry());
  EXPECT_FALSE(ReadText(text, &strict).ok());
  // A file of nothing but unknown tags is empty once they are skipped.
  PoseGraph nothing(&CoreTestRegistry());
  EXPECT_FALSE(ReadText("VERTEX_XYZ 3 1 2 3\n", &nothing, nullptr, options).ok());
}

// A repaired factor is written from its matrix's upper triangle; reading the file back (no
// repair needed any more) must give the matrix the optimizer used.
TEST(G2oRepairInformationTest, RepairedSE3InformationRoundTripsExactly) {
  const std::string text = std::string(kTwoSE3) +
                           "EDGE_TEST_SE3 10 11 1 0 0 0 0 0 1 "
                           "100 20 -10 5 3 -2 -50 8 1 0.5 4 90 -7 2 1 60 25 -9 40 6 -30\n";
  ReadOptions options;
  options.repair_information = true;
  PoseGraph graph(&CoreTestRegistry());
  ASSERT_EQ(testing::ReadTextOrFail(text, &graph, options).repaired_information, 1);
  const Eigen::MatrixXd& repaired = graph.factors()[0].information;
  PoseGraph again(&CoreTestRegistry());
  ASSERT_TRUE(testing::ReadsInto(G2oText(graph), &again));
  EXPECT_EQ(again.factors()[0].information, repaired)
      << "max |difference| " << (again.factors()[0].information - repaired).cwiseAbs().maxCoeff();
}

TEST(G2oReadTest, RefusesToReadIntoANonEmptyGraph) {
  PoseGraph graph(&CoreTestRegistry());
  ASSERT_TRUE(testing::ReadsInto(kTwoSE2, &graph));
  const Status status = ReadText(kRoundTripText, &graph);
  EXPECT_FALSE(status.ok());
  EXPECT_EQ(graph.vertices().size(), 2u);
  EXPECT_TRUE(graph.factors().empty());
}

}  // namespace
}  // namespace cairn
