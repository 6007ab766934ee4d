// PoseGraph: validation of every addition through the API, fixed flags and estimates,
// connected components; over the core's test types (core_test_util.h).
#include "cairn/core/pose_graph.h"

#include <cmath>
#include <limits>

#include "core_test_util.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"

namespace cairn {
namespace {

using testing::CoreTestRegistry;
using ::testing::ElementsAre;
using ::testing::HasSubstr;

Factor SE2Factor(VertexId a, VertexId b,
                 Eigen::MatrixXd information = Eigen::MatrixXd::Identity(3, 3)) {
  Factor factor;
  factor.tag = "EDGE_TEST_SE2";
  factor.vertices = {a, b};
  factor.measurement = {1.0, 0.0, 0.1};
  factor.information = std::move(information);
  return factor;
}

class PoseGraphTest : public ::testing::Test {
 protected:
  PoseGraphTest() : graph_(&CoreTestRegistry()) {
    const double zero[3] = {0, 0, 0};
    const double one[3] = {1, 0, 0.1};
    const double se3[7] = {0, 0, 0, 0, 0, 0, 1};
    EXPECT_TRUE(graph_.AddVertex(0, VertexKind::kSE2, zero).ok());
    EXPECT_TRUE(graph_.AddVertex(1, VertexKind::kSE2, one).ok());
    EXPECT_TRUE(graph_.AddVertex(2, VertexKind::kSE3, se3).ok());
  }

  // The API rejects `factor` with a message naming its tag, and the graph keeps its factors.
  void ExpectRejected(Factor factor, const std::string& why) {
    const size_t before = graph_.factors().size();
    const std::string tag = factor.tag;
    const Status status = graph_.AddFactor(std::move(factor));
    EXPECT_FALSE(status.ok());
    EXPECT_THAT(status.message(), HasSubstr(tag));
    EXPECT_THAT(status.message(), HasSubstr(why));
    EXPECT_EQ(graph_.factors().size(), before);
  }

  PoseGraph graph_;
};

TEST_F(PoseGraphTest, AcceptsAValidFactor) {
  Eigen::Matrix3d information;
  information << 10, 1, 0.5, 1, 20, 2, 0.5, 2, 30;
  const Status status = graph_.AddFactor(SE2Factor(0, 1, information));
  ASSERT_TRUE(status.ok()) << status.ToString();
  ASSERT_EQ(graph_.factors().size(), 1u);
  EXPECT_EQ(graph_.factors()[0].information, Eigen::MatrixXd(information));
}

TEST_F(PoseGraphTest, RejectsNonSymmetricInformation) {
  Eigen::MatrixXd information = Eigen::MatrixXd::Identity(3, 3) * 10;
  information(0, 1) = 1.0;  // (1, 0) stays 0
  ExpectRejected(SE2Factor(0, 1, information), "not symmetric");
}

TEST_F(PoseGraphTest, RejectsBadInformation) {
  ExpectRejected(SE2Factor(0, 1, Eigen::MatrixXd::Identity(6, 6)), "information matrix is 6x6");
  ExpectRejected(SE2Factor(0, 1, -Eigen::MatrixXd::Identity(3, 3)), "not positive definite");
  Eigen::MatrixXd nan = Eigen::MatrixXd::Identity(3, 3);
  nan(2, 2) = std::numeric_limits<double>::quiet_NaN();
  ExpectRejected(SE2Factor(0, 1, nan), "not finite");
  ExpectRejected(SE2Factor(0, 1, Eigen::MatrixXd()), "information matrix is 0x0");
}

TEST_F(PoseGraphTest, RejectsStructuralErrors) {
  ExpectRejected(SE2Factor(0, 7), "missing vertex 7");
  ExpectRejected(SE2Factor(1, 1), "self-loop");
  ExpectRejected(SE2Factor(0, 2), "needs an SE2 vertex");
  Factor three = SE2Factor(0, 1);
  three.vertices.push_back(2);
  ExpectRejected(three, "connects 2 vertices, got 3");
  Factor short_measurement = SE2Factor(0, 1);
  short_measurement.measurement.pop_back();
  ExpectRejected(short_measurement, "needs 3 measurement values");
  Factor nan_measurement = SE2Factor(0, 1);
  nan_measurement.measurement[0] = std::nan("");
  ExpectRejected(nan_measurement, "not finite");
  Factor unknown = SE2Factor(0, 1);
  unknown.tag = "EDGE_NOPE";
  ExpectRejected(unknown, "unknown factor tag");
}

TEST_F(PoseGraphTest, RejectsZeroMeasurementQuaternion) {
  const double se3[7] = {1, 0, 0, 0, 0, 0, 1};
  ASSERT_TRUE(graph_.AddVertex(3, VertexKind::kSE3, se3).ok());
  Factor factor;
  factor.tag = "EDGE_TEST_SE3";
  factor.vertices = {2, 3};
  factor.measurement = {1, 0, 0, 0, 0, 0, 0};
  factor.information = Eigen::MatrixXd::Identity(6, 6);
  ExpectRejected(factor, "quaternion is zero");
  factor.measurement = {1, 0, 0, 0, 0, 0, 2};  // renormalized
  ASSERT_TRUE(graph_.AddFactor(factor).ok());
  EXPECT_EQ(graph_.factors()[0].measurement[6], 1.0);
}

TEST_F(PoseGraphTest, VertexValidation) {
  const double se2[3] = {0, 0, 0};
  Status status = graph_.AddVertex(1, VertexKind::kSE2, se2);
  EXPECT_FALSE(status.ok());
  EXPECT_THAT(status.message(), HasSubstr("duplicate vertex id 1"));
  const double zero_q[7] = {0, 0, 0, 0, 0, 0, 0};
  status = graph_.AddVertex(5, VertexKind::kSE3, zero_q);
  EXPECT_THAT(status.message(), HasSubstr("quaternion is zero"));
  const double inf[3] = {std::numeric_limits<double>::infinity(), 0, 0};
  EXPECT_FALSE(graph_.AddVertex(6, VertexKind::kSE2, inf).ok());
  EXPECT_EQ(graph_.vertices().size(), 3u);
  EXPECT_EQ(graph_.FindVertex(5), nullptr);

  const double unnormalized[7] = {1, 2, 3, 0, 0, 3, 4};
  ASSERT_TRUE(graph_.AddVertex(7, VertexKind::kSE3, unnormalized, /*fixed=*/true).ok());
  const Vertex* v = graph_.FindVertex(7);
  EXPECT_TRUE(v->fixed);
  EXPECT_DOUBLE_EQ(v->estimate[5], 0.6);
  EXPECT_DOUBLE_EQ(v->estimate[6], 0.8);
}

TEST_F(PoseGraphTest, SetFixedAndSetEstimate) {
  ASSERT_TRUE(graph_.SetFixed(1, true).ok());
  EXPECT_TRUE(graph_.FindVertex(1)->fixed);
  ASSERT_TRUE(graph_.SetFixed(1, false).ok());
  EXPECT_FALSE(graph_.FindVertex(1)->fixed);
  EXPECT_EQ(graph_.SetFixed(42, true).code(), Status::Code::kNotFound);

  const double moved[3] = {3, 4, -1};
  ASSERT_TRUE(graph_.SetEstimate(0, moved).ok());
  EXPECT_EQ(graph_.FindVertex(0)->estimate[1], 4.0);
  const double bad[3] = {std::nan(""), 0, 0};
  EXPECT_FALSE(graph_.SetEstimate(0, bad).ok());
  EXPECT_EQ(graph_.FindVertex(0)->estimate[0], 3.0);  // unchanged on error
  const double zero_q[7] = {0, 0, 0, 0, 0, 0, 0};
  EXPECT_FALSE(graph_.SetEstimate(2, zero_q).ok());
  EXPECT_EQ(graph_.FindVertex(2)->estimate[6], 1.0);
  EXPECT_EQ(graph_.SetEstimate(42, moved).code(), Status::Code::kNotFound);
}

TEST_F(PoseGraphTest, RemoveVertexOnlyWhenUnused) {
  ASSERT_TRUE(graph_.AddFactor(SE2Factor(0, 1)).ok());
  EXPECT_EQ(graph_.RemoveVertex(1).code(), Status::Code::kFailedPrecondition);
  EXPECT_EQ(graph_.RemoveVertex(42).code(), Status::Code::kNotFound);
  ASSERT_EQ(graph_.vertices().size(), 3u);
  // Removing the middle vertex moves the later ones down one index.
  const double three[3] = {3, 0, 0};
  ASSERT_TRUE(graph_.AddVertex(3, VertexKind::kSE2, three).ok());
  ASSERT_TRUE(graph_.RemoveVertex(2).ok());
  EXPECT_EQ(graph_.FindVertex(2), nullptr);
  EXPECT_EQ(graph_.VertexIndex(3), 2);
  EXPECT_EQ(graph_.vertices()[2].id, 3);
  EXPECT_EQ(graph_.VertexIndex(1), 1);
  EXPECT_TRUE(graph_.AddVertex(2, VertexKind::kSE2, three).ok());  // the id is free again
}

TEST(PoseGraphComponentsTest, ComponentsAreSortedByLowestId) {
  PoseGraph graph(&CoreTestRegistry());
  const double x[3] = {0, 0, 0};
  // Added out of id order: 7, 3, 5, 1, 9 (isolated), 4.
  for (VertexId id : {7, 3, 5, 1, 9, 4}) ASSERT_TRUE(graph.AddVertex(id, VertexKind::kSE2, x).ok());
  ASSERT_TRUE(graph.AddFactor(SE2Factor(7, 3)).ok());
  ASSERT_TRUE(graph.AddFactor(SE2Factor(5, 1)).ok());
  ASSERT_TRUE(graph.AddFactor(SE2Factor(1, 4)).ok());
  const std::vector<std::vector<int>> components = graph.ConnectedComponents();
  ASSERT_EQ(components.size(), 3u);
  auto ids = [&graph](const std::vector<int>& indices) {
    std::vector<VertexId> out;
    for (int index : indices) out.push_back(graph.vertices()[index].id);
    return out;
  };
  EXPECT_THAT(ids(components[0]), ElementsAre(1, 4, 5));
  EXPECT_THAT(ids(components[1]), ElementsAre(3, 7));
  EXPECT_THAT(ids(components[2]), ElementsAre(9));
}

}  // namespace
}  // namespace cairn
