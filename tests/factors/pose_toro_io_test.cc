// TORO / HOG-Man .graph files into the built-in poses: VERTEX3/EDGE3 (roll-pitch-yaw, the
// documented information mapping checked against a finite-difference Jacobian and chi2), EDGE2
// as the built-in EDGE_SE2, written as g2o and read back, and the real datasets from
// CAIRN_DATA_DIR. The reader's own rules, on the core's test types: tests/core/toro_io_test.cc.
#include <cmath>
#include <fstream>
#include <random>
#include <sstream>
#include <string>

#include <Eigen/Geometry>
#include <Eigen/LU>

#include "builtin_test_util.h"
#include "cairn/core/graph_io.h"
#include "cairn/core/information.h"
#include "cairn/core/pose_graph.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"

namespace cairn {
namespace {

using testing::BuiltinRegistry;

Status ReadToro(const std::string& text, PoseGraph* graph) {
  return testing::ReadText(text, graph, nullptr, ReadOptions(), GraphFormat::kToro, "inline.graph");
}

// R = Rz(yaw) Ry(pitch) Rx(roll), written out by hand.
Eigen::Matrix3d RollPitchYaw(double roll, double pitch, double yaw) {
  Eigen::Matrix3d rx, ry, rz;
  rx << 1, 0, 0, 0, std::cos(roll), -std::sin(roll), 0, std::sin(roll), std::cos(roll);
  ry << std::cos(pitch), 0, std::sin(pitch), 0, 1, 0, -std::sin(pitch), 0, std::cos(pitch);
  rz << std::cos(yaw), -std::sin(yaw), 0, std::sin(yaw), std::cos(yaw), 0, 0, 0, 1;
  return rz * ry * rx;
}

Eigen::Matrix3d RotationOf(const double* xyzq) {
  return Eigen::Quaterniond(xyzq[6], xyzq[3], xyzq[4], xyzq[5]).normalized().toRotationMatrix();
}

// q.vec() of Z^-1 R(rpy) with w >= 0.
Eigen::Vector3d ErrorVector(const Eigen::Matrix3d& z, const Eigen::Vector3d& rpy) {
  Eigen::Quaterniond q(Eigen::Matrix3d(z.transpose() * RollPitchYaw(rpy[0], rpy[1], rpy[2])));
  if (q.w() < 0) q.coeffs() *= -1.0;
  return q.vec();
}

TEST(ToroReadTest, Vertex3IsRollPitchYaw) {
  PoseGraph graph(&BuiltinRegistry());
  const Status status = ReadToro(
      "VERTEX3 0 1 2 3 0.1 0.2 0.3\n"
      "VERTEX3 1 -1 0 0.5 -2.5 1.2 3.0\n"
      "EDGE3 0 1 1 0 0 0 0 0 1 0 0 0 0 0 1 0 0 0 0 1 0 0 0 1 0 0 1 0 1\n",
      &graph);
  ASSERT_TRUE(status.ok()) << status.ToString();
  const Vertex* v0 = graph.FindVertex(0);
  ASSERT_NE(v0, nullptr);
  EXPECT_EQ(v0->tag, kVertexSE3Tag);
  EXPECT_EQ(v0->estimate[0], 1.0);
  EXPECT_EQ(v0->estimate[1], 2.0);
  EXPECT_EQ(v0->estimate[2], 3.0);
  EXPECT_NEAR((RotationOf(v0->estimate.data()) - RollPitchYaw(0.1, 0.2, 0.3)).norm(), 0.0, 1e-14);
  const Vertex* v1 = graph.FindVertex(1);
  EXPECT_NEAR((RotationOf(v1->estimate.data()) - RollPitchYaw(-2.5, 1.2, 3.0)).norm(), 0.0, 1e-14);
  EXPECT_NEAR(Eigen::Map<const Eigen::Vector4d>(v1->estimate.data() + 3).norm(), 1.0, 1e-15);
}

TEST(ToroReadTest, Edge3MeasurementAndInformationMapping) {
  const double z_t[3] = {1.5, -0.5, 0.25};
  const Eigen::Vector3d z_rpy(0.3, -0.2, 0.5);
  // A non-diagonal TORO information on [x y z roll pitch yaw].
  std::mt19937 rng(8);
  const Eigen::MatrixXd toro_information = testing::RandomInformation(6, &rng, 100.0);
  double upper[21];
  SymmetricToUpperTriangle(toro_information, upper);
  std::ostringstream line;
  line.precision(17);
  line << "EDGE3 0 1";
  for (double v : z_t) line << ' ' << v;
  for (int i = 0; i < 3; ++i) line << ' ' << z_rpy[i];
  for (double v : upper) line << ' ' << v;
  PoseGraph graph(&BuiltinRegistry());
  const Status status = ReadToro(
      "VERTEX3 0 0 0 0 0 0 0\nVERTEX3 1 1.5 -0.5 0.25 0.3 -0.2 0.5\n" + line.str() + "\n", &graph);
  ASSERT_TRUE(status.ok()) << status.ToString();
  ASSERT_EQ(graph.factors().size(), 1u);
  const Factor& factor = graph.factors()[0];
  EXPECT_EQ(factor.tag, "EDGE_SE3:QUAT");
  ASSERT_EQ(factor.measurement.size(), 7u);
  for (int i = 0; i < 3; ++i) EXPECT_EQ(factor.measurement[i], z_t[i]);
  const Eigen::Matrix3d z = RollPitchYaw(z_rpy[0], z_rpy[1], z_rpy[2]);
  EXPECT_NEAR((RotationOf(factor.measurement.data()) - z).norm(), 0.0, 1e-14);

  // J = blockdiag(I, d q.vec(Z^-1 R(rpy)) / d rpy at rpy(Z)) by central differences.
  Eigen::Matrix<double, 6, 6> jacobian = Eigen::Matrix<double, 6, 6>::Identity();
  const double h = 1e-6;
  for (int k = 0; k < 3; ++k) {
    Eigen::Vector3d plus = z_rpy, minus = z_rpy;
    plus[k] += h;
    minus[k] -= h;
    jacobian.block<3, 1>(3, 3 + k) = (ErrorVector(z, plus) - ErrorVector(z, minus)) / (2 * h);
  }
  // Near identity it is about I/2; here it is not diagonal.
  EXPECT_GT(std::abs(jacobian(3, 4)) + std::abs(jacobian(4, 5)) + std::abs(jacobian(3, 5)), 1e-3);
  const Eigen::Matrix<double, 6, 6> inverse = jacobian.inverse();
  const Eigen::MatrixXd expected = inverse.transpose() * toro_information * inverse;
  ASSERT_EQ(factor.information.rows(), 6);
  EXPECT_NEAR((factor.information - expected).norm(), 0.0, 1e-7 * expected.norm())
      << "actual\n"
      << factor.information << "\nexpected\n"
      << expected;
  EXPECT_EQ(factor.information, factor.information.transpose());

  // Consequence: for a small rotation-only offset d (in rpy) of vertex 1 from the measurement,
  // cairn's chi2 is TORO's d^T Omega_rr d.
  const Eigen::Vector3d d(2e-5, -1e-5, 3e-5);
  const Eigen::Quaterniond q(
      Eigen::Matrix3d(RollPitchYaw(z_rpy[0] + d[0], z_rpy[1] + d[1], z_rpy[2] + d[2])));
  const double moved[7] = {z_t[0], z_t[1], z_t[2], q.x(), q.y(), q.z(), q.w()};
  ASSERT_TRUE(graph.SetEstimate(1, moved).ok());
  const double chi2 = testing::CostChi2(graph);
  const double toro_chi2 = d.dot(toro_information.bottomRightCorner<3, 3>() * d);
  EXPECT_NEAR(chi2, toro_chi2, 1e-3 * toro_chi2);
}

// The registry's relative-pose factor of VERTEX_SE2 that EDGE2 becomes is, with the built-ins,
// EDGE_SE2.
TEST(ToroReadTest, Edge2IsTheBuiltinEdgeSE2) {
  const std::string text = "VERTEX2 0 0 0 0\nVERTEX2 1 1 0 0\nEDGE2 0 1 1 0 0 1 0 1 1 0 0\n";
  // The relative-pose factor found through the registry is the built-in EDGE_SE2.
  PoseGraph builtin(&BuiltinRegistry());
  ASSERT_TRUE(ReadToro(text, &builtin).ok());
  EXPECT_EQ(builtin.factors()[0].tag, BuiltinRegistry().FindRelativePoseFactor(kVertexSE2Tag)->tag);
  EXPECT_EQ(builtin.factors()[0].tag, "EDGE_SE2");
}

TEST(ToroReadTest, WrittenAsG2oReadsBackTheSameGraph) {
  PoseGraph graph(&BuiltinRegistry());
  ASSERT_TRUE(
      ReadToro("VERTEX2 0 0 0 0\nVERTEX2 1 1 0.1 0.2\nEDGE2 0 1 1 0.1 0.05 10 1 20 30 2 3\n"
               "VERTEX3 5 1 2 3 0.1 0.2 0.3\nVERTEX3 6 2 2 3 0.1 0.25 0.3\n"
               "EDGE3 5 6 1 0 0 0 0.05 0 100 1 2 3 4 5 110 6 7 8 9 120 1 2 3 400 4 5 410 6 420\n",
               &graph)
          .ok());
  std::ostringstream out;
  WriteG2oToStream(graph, out);
  PoseGraph again(&BuiltinRegistry());
  const Status status = testing::ReadText(out.str(), &again);
  ASSERT_TRUE(status.ok()) << status.ToString() << "\n" << out.str();
  ASSERT_EQ(again.vertices().size(), 4u);
  ASSERT_EQ(again.factors().size(), 2u);
  for (size_t i = 0; i < 2; ++i) {
    EXPECT_EQ(again.factors()[i].tag, graph.factors()[i].tag);
    EXPECT_EQ(again.factors()[i].information, graph.factors()[i].information) << i;
  }
  const double chi2 = testing::CostChi2(graph), chi2_again = testing::CostChi2(again);
  EXPECT_NEAR(chi2_again, chi2, 1e-12 * (1 + chi2));
}

// ---------------------------------------------------------------------------------------------
// Real datasets (skipped when CAIRN_DATA_DIR does not have them).

void ExpectDataset(const std::string& file, size_t vertices, size_t factors, VertexKind kind) {
  const std::string path = testing::DataPath(file);
  if (!std::ifstream(path).good()) GTEST_SKIP() << path << " not found (set CAIRN_DATA_DIR)";
  PoseGraph graph(&BuiltinRegistry());
  ReadReport report;
  const Status status = ReadGraph(path, GraphFormat::kAuto, ReadOptions(), &graph, &report);
  ASSERT_TRUE(status.ok()) << status.ToString();
  EXPECT_EQ(graph.vertices().size(), vertices);
  EXPECT_EQ(graph.factors().size(), factors);
  EXPECT_EQ(graph.ConnectedComponents().size(), 1u);
  EXPECT_FALSE(report.vertices_from_factors);
  EXPECT_EQ(report.repaired_information, 0);
  for (const Vertex& vertex : graph.vertices()) ASSERT_TRUE(IsPoseOfKind(vertex, kind));
  const double chi2 = testing::CostChi2(graph);
  EXPECT_TRUE(std::isfinite(chi2));
  EXPECT_GT(chi2, 0.0);
}

TEST(ToroDatasetTest, W10000) { ExpectDataset("w10000.graph", 10000, 64311, VertexKind::kSE2); }

TEST(ToroDatasetTest, SphereSmallNoise) {
  ExpectDataset("sphere_smallnoise.graph", 2200, 8647, VertexKind::kSE3);
}

TEST(ToroDatasetTest, SphereMediumNoise) {
  ExpectDataset("sphere_mednoise.graph", 2200, 8647, VertexKind::kSE3);
}

}  // namespace
}  // namespace cairn
