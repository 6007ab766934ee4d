// Builds a 3-vertex SE2 pose graph in code against an installed cairn, optimizes it and checks
// the result. Exit code 0 on success.
#include <cmath>
#include <cstdio>
#include <utility>

#include <Eigen/Core>

#include "cairn/core/factor.h"
#include "cairn/core/factor_registry.h"
#include "cairn/core/optimizer.h"
#include "cairn/core/pose_graph.h"
#include "cairn/core/status.h"
#include "cairn/factors/builtin_factors.h"

namespace {

int Fail(const char* what, const cairn::Status& status) {
  std::fprintf(stderr, "cairn_install_consumer: %s: %s\n", what, status.ToString().c_str());
  return 1;
}

cairn::Factor Odometry(cairn::VertexId from, cairn::VertexId to, double dx, double dy, double dtheta) {
  cairn::Factor factor;
  factor.tag = "EDGE_SE2";
  factor.vertices = {from, to};
  factor.measurement = {dx, dy, dtheta};
  factor.information = Eigen::Matrix3d::Identity() * 100.0;
  return factor;
}

}  // namespace

int main() {
  cairn::FactorRegistry registry;
  cairn::Status status = cairn::RegisterBuiltinFactors(&registry);
  if (!status.ok()) return Fail("RegisterBuiltinFactors", status);

  // Three poses 1 m apart along x, with a perturbed initial guess; three consistent
  // measurements (two odometry steps and a loop closure from 0 to 2).
  cairn::PoseGraph graph(&registry);
  const double initial[3][3] = {{0.0, 0.0, 0.0}, {1.2, 0.15, 0.1}, {1.8, -0.2, -0.15}};
  for (int i = 0; i < 3; ++i) {
    status = graph.AddVertex(i, cairn::VertexKind::kSE2, initial[i]);
    if (!status.ok()) return Fail("AddVertex", status);
  }
  for (cairn::Factor factor : {Odometry(0, 1, 1.0, 0.0, 0.0), Odometry(1, 2, 1.0, 0.0, 0.0),
                               Odometry(0, 2, 2.0, 0.0, 0.0)}) {
    status = graph.AddFactor(std::move(factor));
    if (!status.ok()) return Fail("AddFactor", status);
  }

  cairn::OptimizerOptions options;
  cairn::OptimizerSummary summary;
  status = cairn::Optimize(&graph, options, &summary);
  if (!status.ok()) return Fail("Optimize", status);

  // Vertex 0 (the lowest id) holds the gauge, so the others must land on x = 1 and x = 2.
  const double expected[3][3] = {{0.0, 0.0, 0.0}, {1.0, 0.0, 0.0}, {2.0, 0.0, 0.0}};
  bool ok = summary.vertices == 3 && summary.factors == 3 && summary.components == 1 &&
            summary.final_chi2 < 1e-8 && summary.final_chi2 < summary.initial_chi2;
  for (int i = 0; i < 3; ++i) {
    const cairn::Vertex* vertex = graph.FindVertex(i);
    for (int k = 0; vertex != nullptr && k < 3; ++k) {
      ok = ok && std::abs(vertex->estimate[k] - expected[i][k]) < 1e-6;
    }
    ok = ok && vertex != nullptr;
  }
  std::printf("cairn_install_consumer: %d vertices, %d factors, chi2 %.3g -> %.3g, %d iterations: %s\n",
              summary.vertices, summary.factors, summary.initial_chi2, summary.final_chi2,
              summary.iterations, ok ? "OK" : "WRONG RESULT");
  return ok ? 0 : 1;
}
