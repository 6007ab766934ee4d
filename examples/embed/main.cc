// An application embedding cairn: it builds a pose graph in code from a built-in factor
// (EDGE_SE3:QUAT odometry) and a custom one (the planar-motion factor of
// examples/custom_factor), optimizes it and prints the result. Exit code 0 when the result is
// right: the poses are back on the floor.
//
// The robot drives a 4 m square on a flat floor; its odometry has a 0.02 rad nose-up pitch
// bias per 1 m step, so the chained initial guess climbs. The planar-motion factors say the
// floor is flat.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <utility>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "cairn/core/factor.h"
#include "cairn/core/factor_registry.h"
#include "cairn/core/pose.h"
#include "cairn/core/pose_graph.h"
#include "cairn/core/status.h"
#include "cairn/factors/builtin_factors.h"
#include "cairn/factors/relative_pose_se3.h"
#include "cairn/solvers/optimizer.h"
#include "planar_motion.h"

namespace {

int Fail(const char* what, const cairn::Status& status) {
  std::fprintf(stderr, "cairn_embed: %s: %s\n", what, status.ToString().c_str());
  return 1;
}

// EDGE_SE3:QUAT from `from` to `to`: measurement [x y z qx qy qz qw], information on
// [t, q.vec()] (0.1 m, ~0.1 rad sigmas).
cairn::Factor Odometry(cairn::VertexId from, cairn::VertexId to, const cairn::SE3& step) {
  cairn::Factor factor;
  factor.tag = cairn::kRelativePoseSE3Tag;
  factor.vertices = {from, to};
  factor.measurement.resize(7);
  step.ToArray(factor.measurement.data());
  Eigen::Matrix<double, 6, 1> diagonal;
  diagonal << 100, 100, 100, 400, 400, 400;
  factor.information = diagonal.asDiagonal();
  return factor;
}

// The custom factor: same height and up axis for two poses (1 cm, 0.01 rad sigmas).
cairn::Factor Planar(cairn::VertexId from, cairn::VertexId to) {
  cairn::Factor factor;
  factor.tag = cairn_examples::kPlanarMotionTag;
  factor.vertices = {from, to};
  factor.information = Eigen::Matrix3d::Identity() * 1e4;
  return factor;
}

double MaxHeight(const cairn::PoseGraph& graph) {
  double height = 0.0;
  for (const cairn::Vertex& vertex : graph.vertices())
    height = std::max(height, std::abs(vertex.estimate[2]));
  return height;
}

}  // namespace

int main() {
  cairn::FactorRegistry registry;
  cairn::Status status = cairn::RegisterBuiltinFactors(&registry);
  if (!status.ok()) return Fail("RegisterBuiltinFactors", status);
  status = cairn_examples::RegisterPlanarMotionFactor(&registry);
  if (!status.ok()) return Fail("RegisterPlanarMotionFactor", status);

  constexpr int kSteps = 16;
  const Eigen::Quaterniond pitch_bias(Eigen::AngleAxisd(-0.02, Eigen::Vector3d::UnitY()));
  cairn::PoseGraph graph(&registry);
  cairn::SE3 pose;  // the initial guess: odometry chained from the origin
  double estimate[7];
  pose.ToArray(estimate);
  status = graph.AddVertex(0, cairn::VertexKind::kSE3, estimate);
  for (int i = 1; status.ok() && i <= kSteps; ++i) {
    const double turn = i % 4 == 0 ? EIGEN_PI / 2 : 0.0;  // left at each corner of the square
    const cairn::SE3 step(
        Eigen::Vector3d(1, 0, 0),
        Eigen::Quaterniond(Eigen::AngleAxisd(turn, Eigen::Vector3d::UnitZ())) * pitch_bias);
    pose = pose * step;
    pose.ToArray(estimate);
    status = graph.AddVertex(i, cairn::VertexKind::kSE3, estimate);
    if (status.ok()) status = graph.AddFactor(Odometry(i - 1, i, step));
    if (status.ok()) status = graph.AddFactor(Planar(i - 1, i));
  }
  if (!status.ok()) return Fail("building the graph", status);
  const double height_before = MaxHeight(graph);

  cairn::OptimizerSummary summary;
  status = cairn::Optimize(&graph, cairn::OptimizerOptions(), &summary);
  if (!status.ok()) return Fail("Optimize", status);
  const double height_after = MaxHeight(graph);

  // Vertex 0 holds the gauge, so "the floor" is its plane z = 0.
  const bool ok = summary.vertices == kSteps + 1 && summary.factors == 2 * kSteps &&
                  summary.converged && height_after < 0.01 && height_before > 0.3;
  std::printf(
      "cairn_embed: %d vertices, %d factors (%d %s), chi2 %.4g -> %.4g in %d iterations, "
      "max |z| %.3f m -> %.4f m: %s\n",
      summary.vertices, summary.factors, kSteps, cairn_examples::kPlanarMotionTag,
      summary.initial_chi2, summary.final_chi2, summary.iterations, height_before, height_after,
      ok ? "OK" : "WRONG RESULT");
  return ok ? 0 : 1;
}
