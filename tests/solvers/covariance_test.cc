// Marginal covariances: a chain with the closed-form answer, agreement with the inverse of the
// numerically differentiated Hessian of chi2, calibration as a 3-sigma gate on simulated graphs
// against their ground truth, and the errors.
#include "cairn/solvers/covariance.h"

#include <algorithm>
#include <cmath>

#include <ceres/covariance.h>

#include "cairn/core/pose.h"
#include "cairn/core/robust_kernel.h"
#include "cairn/solvers/graph_problem.h"
#include "cairn/solvers/optimizer.h"
#include "cairn/toolkit/simulation.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "simulation_test_util.h"

namespace cairn {
namespace {

using testing::BuiltinRegistry;
using ::testing::HasSubstr;

// The world-frame perturbation taking `estimate` to `truth` (covariance.h's coordinates).
Eigen::VectorXd WorldPerturbation(VertexKind kind, const double* estimate, const double* truth) {
  if (kind == VertexKind::kSE2) {
    return Eigen::Vector3d(truth[0] - estimate[0], truth[1] - estimate[1],
                           WrapAngle(truth[2] - estimate[2]));
  }
  const SE3 a = SE3::FromArray(estimate), b = SE3::FromArray(truth);
  const Eigen::AngleAxisd rotation(b.q * a.q.inverse());
  Eigen::VectorXd d(6);
  d << b.t - a.t, rotation.angle() * rotation.axis();
  return d;
}

// The estimate moved by the world-frame perturbation `d`.
void Perturb(VertexKind kind, const Eigen::VectorXd& d, double* estimate) {
  if (kind == VertexKind::kSE2) {
    for (int i = 0; i < 3; ++i) estimate[i] += d[i];
    return;
  }
  SE3 pose = SE3::FromArray(estimate);
  pose.t += d.head<3>();
  const double angle = d.tail<3>().norm();
  if (angle > 0)
    pose.q = Eigen::Quaterniond(Eigen::AngleAxisd(angle, d.tail<3>() / angle)) * pose.q;
  pose.ToArray(estimate);
}

TEST(CovarianceTest, ChainMatchesTheClosedForm) {
  // Odometry along x, heading 0: theta and x variances add up; y gains the heading noise
  // through the lever arm, var(y_k) = k sy^2 + L^2 st^2 sum_{m<k} m^2.
  const double step = 2.0, sx = 0.1, sy = 0.2, st = 0.05;
  const int count = 6;
  PoseGraph graph(&BuiltinRegistry());
  for (int k = 0; k < count; ++k) {
    const double pose[3] = {step * k, 0.0, 0.0};
    ASSERT_TRUE(graph.AddVertex(k, VertexKind::kSE2, pose).ok());
  }
  for (int k = 1; k < count; ++k) {
    Factor factor;
    factor.tag = "EDGE_SE2";
    factor.vertices = {k - 1, k};
    factor.measurement = {step, 0.0, 0.0};
    factor.information = Eigen::Vector3d(1 / (sx * sx), 1 / (sy * sy), 1 / (st * st)).asDiagonal();
    ASSERT_TRUE(graph.AddFactor(factor).ok());
  }
  std::vector<VertexCovariance> covariances;
  const Status status = ComputeMarginalCovariances(graph, {}, &covariances);
  ASSERT_TRUE(status.ok()) << status.ToString();
  ASSERT_EQ(covariances.size(), static_cast<size_t>(count));
  EXPECT_TRUE(covariances[0].gauge);
  EXPECT_TRUE(covariances[0].covariance.isZero());
  for (int k = 1; k < count; ++k) {
    const Eigen::MatrixXd& c = covariances[k].covariance;
    double lever_squares = 0, levers = 0;
    for (int m = 0; m < k; ++m) {
      lever_squares += m * m;
      levers += m;
    }
    EXPECT_FALSE(covariances[k].gauge);
    EXPECT_NEAR(c(0, 0), k * sx * sx, 1e-10) << k;
    EXPECT_NEAR(c(1, 1), k * sy * sy + step * step * st * st * lever_squares, 1e-10) << k;
    EXPECT_NEAR(c(2, 2), k * st * st, 1e-10) << k;
    EXPECT_NEAR(c(1, 2), step * st * st * levers, 1e-10) << k;
    EXPECT_NEAR(c(0, 1), 0.0, 1e-10) << k;
  }
}

// At a zero-residual optimum the Hessian of chi2 is exactly 2 J^T J, so its inverse (over the
// non-gauge vertices, times 2) is the joint covariance; differentiated numerically in the
// world-frame coordinates, it checks Ceres, the tangent conversion and the gauge at once.
TEST(CovarianceTest, AgreesWithTheInverseOfTheNumericalHessian) {
  SimulationOptions simulation;
  simulation.pose_count = 12;
  simulation.poses_per_ring = 4;
  simulation.translation_sigma = 0.2;
  simulation.rotation_sigma = 0.1;
  SimulatedGraph truth;
  PoseGraph noisy = testing::Simulated(simulation, &truth);
  // The same graph with exact measurements, at the truth.
  PoseGraph graph(&BuiltinRegistry());
  for (size_t i = 0; i < truth.ids.size(); ++i) {
    ASSERT_TRUE(graph.AddVertex(truth.ids[i], VertexKind::kSE3, truth.ground_truth[i].data()).ok());
  }
  for (Factor factor : noisy.factors()) {
    const SE3 exact = SE3::FromArray(truth.ground_truth[factor.vertices[0]].data())
                          .Between(SE3::FromArray(truth.ground_truth[factor.vertices[1]].data()));
    exact.ToArray(factor.measurement.data());
    factor.source_text.clear();
    ASSERT_TRUE(graph.AddFactor(factor).ok());
  }
  const int free = static_cast<int>(truth.ids.size()) - 1;  // vertex 0 is the gauge
  const int n = 6 * free;
  const auto chi2_at = [&](const Eigen::VectorXd& d) {
    PoseGraph moved = graph;
    for (int v = 0; v < free; ++v) {
      double estimate[7];
      std::copy_n(graph.vertices()[v + 1].estimate.data(), 7, estimate);
      Perturb(VertexKind::kSE3, d.segment<6>(6 * v), estimate);
      EXPECT_TRUE(moved.SetEstimate(v + 1, estimate).ok());
    }
    double chi2 = 0;
    EXPECT_TRUE(ComputeChi2(moved, &chi2).ok());
    return chi2;
  };
  const double h = 1e-4;
  Eigen::MatrixXd hessian(n, n);
  for (int i = 0; i < n; ++i) {
    for (int j = i; j < n; ++j) {
      Eigen::VectorXd pp = Eigen::VectorXd::Zero(n), pm = pp, mp = pp, mm = pp;
      pp[i] += h, pp[j] += h;
      pm[i] += h, pm[j] -= h;
      mp[i] -= h, mp[j] += h;
      mm[i] -= h, mm[j] -= h;
      hessian(i, j) = hessian(j, i) =
          (chi2_at(pp) - chi2_at(pm) - chi2_at(mp) + chi2_at(mm)) / (4 * h * h);
    }
  }
  const Eigen::MatrixXd joint = (0.5 * hessian).inverse();

  std::vector<VertexCovariance> covariances;
  const Status status = ComputeMarginalCovariances(graph, {0, 3, 7, 11}, &covariances);
  ASSERT_TRUE(status.ok()) << status.ToString();
  ASSERT_EQ(covariances.size(), 4u);
  EXPECT_TRUE(covariances[0].gauge);
  for (int k = 1; k < 4; ++k) {
    const int v = static_cast<int>(covariances[k].id);
    const Eigen::MatrixXd expected = joint.block<6, 6>(6 * (v - 1), 6 * (v - 1));
    EXPECT_LT((covariances[k].covariance - expected).norm(), 1e-4 * expected.norm())
        << "vertex " << v << "\n"
        << covariances[k].covariance << "\n"
        << expected;
  }
}

// ceres::Covariance (sparse QR) on the same problem, in covariance.h's coordinates: the
// reference the block Cholesky path replaced. Blocks for vertex pairs (a, b).
Eigen::MatrixXd CeresCovarianceBlock(const PoseGraph& graph, int a, int b) {
  internal::GraphProblem problem(graph);
  OptimizerSummary gauge;
  EXPECT_TRUE(problem.Build(/*robust=*/true, &gauge).ok());
  ceres::Covariance::Options options;
  options.algorithm_type = ceres::SPARSE_QR;
  ceres::Covariance covariance(options);
  const double* block_a = problem.Block(a);
  const double* block_b = problem.Block(b);
  const std::vector<std::pair<const double*, const double*>> blocks = {{block_a, block_b}};
  EXPECT_TRUE(covariance.Compute(blocks, problem.problem()));
  VertexKind kind = VertexKind::kSE2;
  EXPECT_TRUE(PoseKindOfTag(graph.vertices()[a].tag, &kind));
  const int size = kind == VertexKind::kSE2 ? 3 : 6;
  Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> tangent(size, size);
  EXPECT_TRUE(covariance.GetCovarianceBlockInTangentSpace(block_a, block_b, tangent.data()));
  Eigen::VectorXd scale = Eigen::VectorXd::Ones(size);
  if (kind == VertexKind::kSE3)
    scale.tail<3>().setConstant(2.0);  // half rotation vector -> rotation vector
  return scale.asDiagonal() * tangent * scale.asDiagonal();
}

TEST(CovarianceTest, MatchesCeresCovarianceWithRobustKernels) {
  for (World world : {World::kManhattan, World::kSphere}) {
    SCOPED_TRACE(WorldName(world));
    SimulationOptions simulation;
    simulation.world = world;
    simulation.pose_count = IsPlanarWorld(world) ? 120 : 50;
    simulation.poses_per_ring = 10;
    simulation.seed = 5;
    PoseGraph graph = testing::Simulated(simulation);
    RobustKernel cauchy;
    cauchy.type = RobustKernel::Type::kCauchy;
    for (size_t f = 0; f < graph.factors().size(); f += 3)
      ASSERT_TRUE(graph.SetRobustKernel(f, cauchy).ok());
    OptimizerSummary summary;
    ASSERT_TRUE(Optimize(&graph, OptimizerOptions(), &summary).ok());

    std::vector<VertexCovariance> marginals;
    ASSERT_TRUE(ComputeMarginalCovariances(graph, {}, &marginals).ok());
    const int n = static_cast<int>(graph.vertices().size());
    for (int v : {1, n / 3, n / 2, n - 1}) {
      const Eigen::MatrixXd expected = CeresCovarianceBlock(graph, v, v);
      EXPECT_LT((marginals[v].covariance - expected).norm(), 1e-6 * expected.norm())
          << "vertex " << v;
    }
    // Joint blocks: the diagonal ones are the marginals, the cross block Ceres' (a, b) block.
    const VertexId a = graph.vertices()[2].id, b = graph.vertices()[n - 2].id;
    std::vector<JointCovariance> joint;
    ASSERT_TRUE(ComputeJointCovariances(graph, {{a, b}}, &joint).ok());
    ASSERT_EQ(joint.size(), 1u);
    const int size = IsPlanarWorld(world) ? 3 : 6;
    ASSERT_EQ(joint[0].covariance.rows(), 2 * size);
    EXPECT_EQ(joint[0].first, a);
    EXPECT_EQ(joint[0].second, b);
    EXPECT_LT((joint[0].covariance.topLeftCorner(size, size) - marginals[2].covariance).norm(),
              1e-9 * marginals[2].covariance.norm());
    const Eigen::MatrixXd cross = CeresCovarianceBlock(graph, 2, n - 2);
    EXPECT_LT((joint[0].covariance.topRightCorner(size, size) - cross).norm(), 1e-6 * cross.norm());
  }
}

TEST(CovarianceTest, ReportsWhatItTook) {
  SimulationOptions simulation;
  simulation.world = World::kManhattan;
  simulation.pose_count = 60;
  PoseGraph graph = testing::Simulated(simulation);
  std::vector<std::string> stages;
  CovarianceOptions options;
  options.progress = [&](const std::string& stage, double) { stages.push_back(stage); };
  CovarianceReport report;
  std::vector<VertexCovariance> covariances;
  ASSERT_TRUE(ComputeMarginalCovariances(graph, {}, options, &covariances, &report).ok());
  EXPECT_EQ(stages.size(), 3u);
  EXPECT_EQ(report.ordering, "amd");
  EXPECT_GT(report.factor_entries, 0);
  EXPECT_GE(report.seconds, report.factorization_seconds);
}

// The front-end's use: the true pose lies inside the 3-sigma ellipsoid about the estimate as
// often as the chi2 distribution says (Mahalanobis distance squared ~ chi2(dof)).
TEST(CovarianceTest, CalibratedAsAThreeSigmaGateOnSimulatedGraphs) {
  for (World world : {World::kManhattan, World::kSphere}) {
    SCOPED_TRACE(WorldName(world));
    const bool planar = IsPlanarWorld(world);
    const double dof = planar ? 3 : 6, gate = planar ? 14.156 : 20.062;  // 99.73% quantiles
    double sum = 0;
    int inside = 0, total = 0;
    for (uint32_t seed = 1; seed <= 12; ++seed) {
      SimulationOptions simulation;
      simulation.world = world;
      simulation.pose_count = planar ? 150 : 60;
      simulation.poses_per_ring = 10;
      simulation.translation_sigma = 0.05;
      simulation.rotation_sigma = 0.02;
      simulation.seed = seed;
      SimulatedGraph truth;
      PoseGraph graph = testing::Simulated(simulation, &truth);
      OptimizerSummary summary;
      ASSERT_TRUE(Optimize(&graph, OptimizerOptions(), &summary).ok());
      std::vector<VertexCovariance> covariances;
      ASSERT_TRUE(ComputeMarginalCovariances(graph, {}, &covariances).ok());
      for (size_t i = 1; i < covariances.size(); ++i) {  // vertex 0: gauge, at the truth
        const Vertex& vertex = graph.vertices()[i];
        const Eigen::VectorXd d = WorldPerturbation(covariances[i].kind, vertex.estimate.data(),
                                                    truth.ground_truth[i].data());
        double distance = 0;
        ASSERT_TRUE(MahalanobisSquared(covariances[i], d, &distance).ok());
        sum += distance;
        inside += distance < gate;
        ++total;
      }
    }
    // Poses of one graph are correlated, so the bands are wider than for independent samples.
    EXPECT_NEAR(sum / total / dof, 1.0, 0.25) << "mean squared distance per dof";
    EXPECT_GT(static_cast<double>(inside) / total, 0.97);
  }
}

// The factor indices of `graph`'s loop closures (binary factors between non-consecutive ids).
std::vector<size_t> LoopClosureIndices(const PoseGraph& graph) {
  std::vector<size_t> closures;
  for (size_t f = 0; f < graph.factors().size(); ++f) {
    const Factor& factor = graph.factors()[f];
    if (IsBinaryFactor(factor) && ClassifyEdge(factor) == EdgeKind::kLoopClosure)
      closures.push_back(f);
  }
  return closures;
}

// A candidate's gate distance is the chi2 the graph gains when the candidate joins it and is
// solved again (exact for a linear model; to first order here), on loop closures left out of
// simulated graphs, planar and 3D.
TEST(CovarianceTest, GateDistanceIsTheChi2ACandidateAdds) {
  for (World world : {World::kManhattan, World::kSphere}) {
    SCOPED_TRACE(WorldName(world));
    const testing::Planted planted = testing::PlantedGraph(world, 200, 0.0, 6);
    const std::vector<size_t> closures = LoopClosureIndices(planted.graph);
    ASSERT_GE(closures.size(), 4u);
    for (size_t k = 0; k < 4; ++k) {
      const size_t left_out = closures[k * (closures.size() - 1) / 3];
      PoseGraph without(&BuiltinRegistry());
      for (const Vertex& vertex : planted.graph.vertices())
        ASSERT_TRUE(without.AddVertex(vertex).ok());
      for (size_t f = 0; f < planted.graph.factors().size(); ++f) {
        if (f == left_out) continue;
        ASSERT_TRUE(without.AddFactor(planted.graph.factors()[f]).ok());
      }
      OptimizerSummary before;
      ASSERT_TRUE(Optimize(&without, OptimizerOptions(), &before).ok());
      std::vector<double> distances;
      const Factor& candidate = planted.graph.factors()[left_out];
      ASSERT_TRUE(ComputeFactorGateDistances(without, {candidate}, &distances).ok());
      ASSERT_EQ(distances.size(), 1u);
      PoseGraph with = without;
      ASSERT_TRUE(with.AddFactor(candidate).ok());
      OptimizerSummary after;
      ASSERT_TRUE(Optimize(&with, OptimizerOptions::FromEstimates(), &after).ok());
      const double added = after.final_chi2 - before.final_chi2;
      EXPECT_GT(distances[0], 0.0);
      EXPECT_NEAR(distances[0], added, 0.02 * added + 1e-6) << "closure " << left_out;
    }
  }
}

// A group's leave-out distance is the chi2 the graph loses when the group is removed and the
// rest solved again (exact for a linear model; to first order here), for groups of three loop
// closures, planar and 3D.
TEST(CovarianceTest, LeaveOutDistanceIsTheChi2AGroupHolds) {
  for (World world : {World::kManhattan, World::kSphere}) {
    SCOPED_TRACE(WorldName(world));
    testing::Planted planted = testing::PlantedGraph(world, 200, 0.0, 6);
    OptimizerSummary with_summary;
    ASSERT_TRUE(Optimize(&planted.graph, OptimizerOptions(), &with_summary).ok());
    const std::vector<size_t> closures = LoopClosureIndices(planted.graph);
    ASSERT_GE(closures.size(), 9u);
    for (size_t k = 0; k < 3; ++k) {
      const std::vector<size_t> group = {closures[3 * k], closures[3 * k + 1],
                                         closures[closures.size() - 1 - k]};
      std::vector<double> distances;
      ASSERT_TRUE(ComputeLeaveOutDistances(planted.graph, {group}, &distances).ok());
      ASSERT_EQ(distances.size(), 1u);
      PoseGraph without(&BuiltinRegistry());
      for (const Vertex& vertex : planted.graph.vertices())
        ASSERT_TRUE(without.AddVertex(vertex).ok());
      double group_chi2 = 0.0;
      std::vector<double> chi2;
      ASSERT_TRUE(ComputeFactorChi2s(planted.graph, &chi2).ok());
      for (size_t f = 0; f < planted.graph.factors().size(); ++f) {
        if (std::count(group.begin(), group.end(), f) > 0) {
          group_chi2 += chi2[f];
          continue;
        }
        ASSERT_TRUE(without.AddFactor(planted.graph.factors()[f]).ok());
      }
      OptimizerSummary without_summary;
      ASSERT_TRUE(Optimize(&without, OptimizerOptions::FromEstimates(), &without_summary).ok());
      const double lost = with_summary.final_chi2 - without_summary.final_chi2;
      EXPECT_GT(distances[0], group_chi2);  // (I - J C J^T)^-1 >= I
      EXPECT_NEAR(distances[0], lost, 0.02 * lost + 1e-6) << "group " << k;
    }
  }
  std::vector<double> distances;
  EXPECT_EQ(ComputeLeaveOutDistances(testing::PlantedGraph(World::kManhattan, 20, 0.0, 1).graph,
                                     {{100000}}, &distances)
                .code(),
            Status::Code::kInvalidArgument);
}

// Gate and leave-out distances are chi2 statistics: robust kernels on the graph's closures
// leave them as they are.
TEST(CovarianceTest, GateAndLeaveOutDistancesIgnoreRobustKernels) {
  testing::Planted planted = testing::PlantedGraph(World::kManhattan, 200, 0.0, 6);
  OptimizerSummary summary;
  ASSERT_TRUE(Optimize(&planted.graph, OptimizerOptions(), &summary).ok());
  const std::vector<size_t> closures = LoopClosureIndices(planted.graph);
  ASSERT_GE(closures.size(), 3u);
  Factor candidate = planted.graph.factors()[closures[0]];
  candidate.measurement[0] += 0.3;  // a closure the map disagrees with a little
  const std::vector<std::vector<size_t>> groups = {{closures[1], closures[2]}};
  std::vector<double> gate, leave_out;
  ASSERT_TRUE(ComputeFactorGateDistances(planted.graph, {candidate}, &gate).ok());
  ASSERT_TRUE(ComputeLeaveOutDistances(planted.graph, groups, &leave_out).ok());
  PoseGraph robust = planted.graph;
  RobustKernel cauchy;
  cauchy.type = RobustKernel::Type::kCauchy;
  cauchy.width = 0.1;  // small enough to weigh the closures down
  ASSERT_TRUE(SetLoopClosureRobustKernels(cauchy, &robust, nullptr).ok());
  std::vector<double> robust_gate, robust_leave_out;
  ASSERT_TRUE(ComputeFactorGateDistances(robust, {candidate}, &robust_gate).ok());
  ASSERT_TRUE(ComputeLeaveOutDistances(robust, groups, &robust_leave_out).ok());
  EXPECT_NEAR(robust_gate[0], gate[0], 1e-9 * gate[0]);
  EXPECT_NEAR(robust_leave_out[0], leave_out[0], 1e-9 * leave_out[0]);
  EXPECT_TRUE(std::isfinite(robust_leave_out[0]));
}

TEST(CovarianceTest, GateRefusesUnknownVerticesAndTags) {
  PoseGraph graph(&BuiltinRegistry());
  ASSERT_TRUE(
      testing::ReadsInto("VERTEX_SE2 0 0 0 0\nVERTEX_SE2 1 1 0 0\nVERTEX_SE2 2 5 5 0\n"
                         "EDGE_SE2 0 1 1 0 0 1 0 0 1 0 1\n",
                         &graph));
  Factor candidate = graph.factors()[0];
  std::vector<double> distances = {7.0};
  candidate.vertices = {0, 4};
  EXPECT_THAT(ComputeFactorGateDistances(graph, {candidate}, &distances).message(),
              HasSubstr("vertex 4 does not exist"));
  candidate.vertices = {0, 2};
  EXPECT_THAT(ComputeFactorGateDistances(graph, {candidate}, &distances).message(),
              HasSubstr("vertex 2 is in no factor"));
  candidate.vertices = {0, 1};
  candidate.tag = "EDGE_NOPE";
  EXPECT_THAT(ComputeFactorGateDistances(graph, {candidate}, &distances).message(),
              HasSubstr("unknown factor tag EDGE_NOPE"));
  EXPECT_EQ(distances, std::vector<double>{7.0});  // untouched
}

TEST(CovarianceTest, MahalanobisLeavesOutGaugeCoordinates) {
  VertexCovariance c;
  c.kind = VertexKind::kSE2;
  c.covariance = Eigen::Vector3d(4.0, 1.0, 0.0).asDiagonal();  // theta held
  double distance = 0;
  ASSERT_TRUE(MahalanobisSquared(c, Eigen::Vector3d(2.0, 3.0, 0.0), &distance).ok());
  EXPECT_DOUBLE_EQ(distance, 1.0 + 9.0);
  EXPECT_FALSE(MahalanobisSquared(c, Eigen::Vector2d(1.0, 1.0), &distance).ok());
  EXPECT_FALSE(MahalanobisSquared(c, Eigen::Vector3d(NAN, 0, 0), &distance).ok());
}

TEST(CovarianceTest, ErrorsNameTheProblem) {
  PoseGraph graph(&BuiltinRegistry());
  std::vector<VertexCovariance> covariances(1);
  EXPECT_FALSE(ComputeMarginalCovariances(graph, {}, &covariances).ok());  // no factors

  ASSERT_TRUE(
      testing::ReadsInto("VERTEX_SE2 0 0 0 0\nVERTEX_SE2 1 1 0 0\nVERTEX_SE2 2 5 5 0\n"
                         "EDGE_SE2 0 1 1 0 0 1 0 0 1 0 1\n",
                         &graph));
  Status status = ComputeMarginalCovariances(graph, {4}, &covariances);
  EXPECT_THAT(status.message(), HasSubstr("no vertex 4"));
  status = ComputeMarginalCovariances(graph, {2}, &covariances);
  EXPECT_THAT(status.message(), HasSubstr("vertex 2 is in no factor"));
  EXPECT_EQ(covariances.size(), 1u);  // untouched

  // Position priors on three collinear SE3 poses: the roll about their line is free.
  PoseGraph collinear(&BuiltinRegistry());
  ASSERT_TRUE(testing::ReadsInto(
      "VERTEX_SE3:QUAT 0 0 0 0 0 0 0 1\nVERTEX_SE3:QUAT 1 1 0 0 0 0 0 1\n"
      "VERTEX_SE3:QUAT 2 2 0 0 0 0 0 1\n"
      "EDGE_SE3:QUAT 0 1 1 0 0 0 0 0 1 1 0 0 0 0 0 1 0 0 0 0 1 0 0 0 1 0 0 1 0 1\n"
      "EDGE_SE3:QUAT 1 2 1 0 0 0 0 0 1 1 0 0 0 0 0 1 0 0 0 0 1 0 0 0 1 0 0 1 0 1\n"
      "EDGE_SE3_XYZ_PRIOR 0 0 0 0 0 1 0 0 1 0 1\n"
      "EDGE_SE3_XYZ_PRIOR 1 0 1 0 0 1 0 0 1 0 1\n"
      "EDGE_SE3_XYZ_PRIOR 2 0 2 0 0 1 0 0 1 0 1\n",
      &collinear));
  status = ComputeMarginalCovariances(collinear, {}, &covariances);
  EXPECT_THAT(status.message(), HasSubstr("rank deficient"));
}

}  // namespace
}  // namespace cairn
