// Coarse edges (item 2) with a closed-form answer: a chain of two relative poses 0 -> 1 -> 2.
// The coarse edge 0 -> 2 has mean Z01 * Z12 and covariance (in its error coordinates) the
// first-order propagation of the two edges' covariances through the composition.
#include <functional>

#include <Eigen/LU>

#include "cairn/core/pose.h"
#include "cairn/factors/relative_pose_se3.h"
#include "cairn/hierarchy/coarse_edge.h"
#include "hierarchy/hierarchy_test_util.h"

namespace cairn::testing {
namespace {

// Numeric Jacobian (central differences) of f: R^n -> R^m at 0.
Eigen::MatrixXd NumericJacobian(const std::function<Eigen::VectorXd(const Eigen::VectorXd&)>& f,
                                int n) {
  const double h = 1e-6;
  const Eigen::VectorXd f0 = f(Eigen::VectorXd::Zero(n));
  Eigen::MatrixXd j(f0.size(), n);
  for (int i = 0; i < n; ++i) {
    Eigen::VectorXd d = Eigen::VectorXd::Zero(n);
    d[i] = h;
    j.col(i) = (f(d) - f(-d)) / (2 * h);
  }
  return j;
}

// The coarse edge's covariance (the inverse of `information`) is the two input edges'
// covariances (inverses of info01, info12, independent) propagated through `j`, the Jacobian of
// the coarse error with respect to the two edges' errors.
void ExpectPropagatedCovariance(const Eigen::MatrixXd& j, const Eigen::MatrixXd& info01,
                                const Eigen::MatrixXd& info12, const Eigen::MatrixXd& information) {
  const int n = static_cast<int>(info01.rows());
  Eigen::MatrixXd input = Eigen::MatrixXd::Zero(2 * n, 2 * n);
  input.topLeftCorner(n, n) = info01.inverse();
  input.bottomRightCorner(n, n) = info12.inverse();
  const Eigen::MatrixXd expected = j * input * j.transpose();
  const Eigen::MatrixXd actual = information.inverse();
  EXPECT_LT((actual - expected).norm(), 1e-6 * expected.norm()) << "actual\n"
                                                                << actual << "\nexpected\n"
                                                                << expected;
}

TEST(CoarseEdge, ChainOfTwoSE2EdgesIsTheirCompositionWithPropagatedCovariance) {
  PoseGraph graph(&BuiltinRegistry());
  const SE2 z01(1.0, 0.2, 0.3), z12(0.5, -0.4, -0.8);
  std::mt19937 rng(2);
  const Eigen::MatrixXd info01 = RandomInformation(3, &rng, 50.0),
                        info12 = RandomInformation(3, &rng, 20.0);
  const double p0[3] = {0.3, -1.0, 0.5};
  double p1[3], p2[3];
  (SE2::FromArray(p0) * z01).ToArray(p1);
  (SE2::FromArray(p1) * z12).ToArray(p2);
  p1[0] += 0.05;  // a start away from the optimum: the sub-problem must be optimized
  p2[2] -= 0.1;
  ASSERT_TRUE(graph.AddVertex(0, VertexKind::kSE2, p0).ok());
  ASSERT_TRUE(graph.AddVertex(1, VertexKind::kSE2, p1).ok());
  ASSERT_TRUE(graph.AddVertex(2, VertexKind::kSE2, p2).ok());
  Factor f01 = Se2Edge(0, 1, z01.t.x(), z01.t.y(), z01.theta),
         f12 = Se2Edge(1, 2, z12.t.x(), z12.t.y(), z12.theta);
  f01.information = info01;
  f12.information = info12;
  ASSERT_TRUE(graph.AddFactor(f01).ok());
  ASSERT_TRUE(graph.AddFactor(f12).ok());

  Factor edge;
  const Status status = ComputeCoarseEdge(graph, {0, 1, 2}, 0, 2, 5, &edge);
  ASSERT_TRUE(status.ok()) << status.ToString();
  EXPECT_EQ(edge.tag, "EDGE_SE2");
  EXPECT_EQ(edge.vertices, (std::vector<VertexId>{0, 2}));
  const SE2 z02 = z01 * z12;
  EXPECT_NEAR(edge.measurement[0], z02.t.x(), 1e-9);
  EXPECT_NEAR(edge.measurement[1], z02.t.y(), 1e-9);
  EXPECT_NEAR(WrapAngle(edge.measurement[2] - z02.theta), 0.0, 1e-9);

  // Error coordinates e of an EDGE_SE2: Xi^-1 Xj = Z * SE2(e). Propagate e01, e12 to e02.
  auto coarse_error = [&](const Eigen::VectorXd& e) {
    const SE2 x2 = z01 * SE2(e[0], e[1], e[2]) * z12 * SE2(e[3], e[4], e[5]);
    const SE2 d = z02.Between(x2);
    return Eigen::Vector3d(d.t.x(), d.t.y(), d.theta).eval();
  };
  const Eigen::MatrixXd j = NumericJacobian(
      [&](const Eigen::VectorXd& e) -> Eigen::VectorXd { return coarse_error(e); }, 6);
  ExpectPropagatedCovariance(j, info01, info12, edge.information);
}

TEST(CoarseEdge, ChainOfTwoSE3EdgesIsTheirCompositionWithPropagatedCovariance) {
  PoseGraph graph(&BuiltinRegistry());
  std::mt19937 rng(4);
  const SE3 z01(Eigen::Vector3d(1.0, 0.2, -0.3), RandomQuaternion(&rng));
  const SE3 z12(Eigen::Vector3d(0.4, -0.6, 0.2), RandomQuaternion(&rng));
  const Eigen::MatrixXd info01 = RandomInformation(6, &rng, 40.0),
                        info12 = RandomInformation(6, &rng, 30.0);
  double p0[7], p1[7], p2[7];
  const SE3 x0(Eigen::Vector3d(2, 1, 0), RandomQuaternion(&rng));
  x0.ToArray(p0);
  (x0 * z01).ToArray(p1);
  (x0 * z01 * z12).ToArray(p2);
  p1[1] += 0.05;
  ASSERT_TRUE(graph.AddVertex(0, VertexKind::kSE3, p0).ok());
  ASSERT_TRUE(graph.AddVertex(1, VertexKind::kSE3, p1).ok());
  ASSERT_TRUE(graph.AddVertex(2, VertexKind::kSE3, p2).ok());
  for (auto [a, b, z, info] : {std::tuple{0, 1, z01, info01}, std::tuple{1, 2, z12, info12}}) {
    Factor f;
    f.tag = kRelativePoseSE3Tag;
    f.vertices = {a, b};
    f.measurement.resize(7);
    z.ToArray(f.measurement.data());
    f.information = info;
    ASSERT_TRUE(graph.AddFactor(f).ok());
  }
  Factor edge;
  const Status status = ComputeCoarseEdge(graph, {0, 1, 2}, 0, 2, 5, &edge);
  ASSERT_TRUE(status.ok()) << status.ToString();
  EXPECT_EQ(edge.tag, "EDGE_SE3:QUAT");
  const SE3 z02 = z01 * z12;
  const SE3 measured = SE3::FromArray(edge.measurement.data());
  EXPECT_LT((measured.t - z02.t).norm(), 1e-9);
  EXPECT_LT(measured.q.angularDistance(z02.q), 1e-9);

  // Error coordinates of an EDGE_SE3:QUAT: Xi^-1 Xj = Z * E(e), E = (e_t, q(e_v, sqrt(1 -
  // |e_v|^2))).
  auto from_error = [](const Eigen::VectorXd& e, int at) {
    const Eigen::Vector3d v = e.segment<3>(at + 3);
    return SE3(e.segment<3>(at),
               Eigen::Quaterniond(std::sqrt(1.0 - v.squaredNorm()), v.x(), v.y(), v.z()));
  };
  auto coarse_error = [&](const Eigen::VectorXd& e) -> Eigen::VectorXd {
    const SE3 d = z02.Between(z01 * from_error(e, 0) * z12 * from_error(e, 6));
    Eigen::Quaterniond q = d.q;
    if (q.w() < 0) q.coeffs() *= -1.0;
    Eigen::VectorXd out(6);
    out << d.t, q.vec();
    return out;
  };
  const Eigen::MatrixXd j = NumericJacobian(coarse_error, 12);
  ExpectPropagatedCovariance(j, info01, info12, edge.information);
}

TEST(CoarseEdge, BadInputIsAStatus) {
  PoseGraph graph(&BuiltinRegistry());
  const double p[3] = {0, 0, 0};
  ASSERT_TRUE(graph.AddVertex(0, VertexKind::kSE2, p).ok());
  ASSERT_TRUE(graph.AddVertex(1, VertexKind::kSE2, p).ok());
  ASSERT_TRUE(graph.AddVertex(2, VertexKind::kSE2, p).ok());
  ASSERT_TRUE(graph.AddFactor(Se2Edge(0, 1, 1, 0, 0)).ok());
  Factor edge;
  EXPECT_EQ(ComputeCoarseEdge(graph, {0, 1}, 0, 0, 5, &edge).code(),
            Status::Code::kInvalidArgument);
  EXPECT_EQ(ComputeCoarseEdge(graph, {0, 1, 7}, 0, 1, 5, &edge).code(), Status::Code::kNotFound);
  EXPECT_EQ(ComputeCoarseEdge(graph, {0, 1}, 0, 2, 5, &edge).code(),
            Status::Code::kInvalidArgument);
  // 2 is not connected to 0 in the sub-problem: unobservable.
  const Status status = ComputeCoarseEdge(graph, {0, 1, 2}, 0, 2, 5, &edge);
  EXPECT_EQ(status.code(), Status::Code::kFailedPrecondition) << status.ToString();
  EXPECT_EQ(ComputeCoarsePrior(graph, {0, 1}, 0, 5, &edge).code(),
            Status::Code::kFailedPrecondition);
}

}  // namespace
}  // namespace cairn::testing
