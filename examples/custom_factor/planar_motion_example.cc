// A custom factor registered in code: the planar-motion constraint (planar_motion.h) joins the
// built-ins in one registry and is then read from a file, optimized and written like any of them.
//
//   planar_motion_example [FILE.g2o] [OUTPUT.g2o]
//
// FILE defaults to this directory's planar_loop.g2o. Prints how far the poses are off the
// floor (the plane z = 0 of vertex 0, which holds the gauge) before and after optimization.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>

#include <Eigen/Geometry>

#include "cairn/core/factor_registry.h"
#include "cairn/core/graph_io.h"
#include "cairn/core/pose_graph.h"
#include "cairn/factors/builtin_factors.h"
#include "cairn/solvers/optimizer.h"
#include "planar_motion.h"

#ifndef CAIRN_PLANAR_LOOP_FILE
#define CAIRN_PLANAR_LOOP_FILE "planar_loop.g2o"
#endif

namespace {

int Fail(const cairn::Status& status) {
  std::fprintf(stderr, "planar_motion_example: %s\n", status.message().c_str());
  return 1;
}

// Largest |z| (metres) and largest tilt of a pose's up axis from the floor normal (radians).
void OffFloor(const cairn::PoseGraph& graph, double* height, double* tilt) {
  *height = 0.0;
  *tilt = 0.0;
  for (const cairn::Vertex& vertex : graph.vertices()) {
    if (!cairn::IsPoseOfKind(vertex, cairn::VertexKind::kSE3)) continue;
    const Eigen::Quaterniond q(vertex.estimate[6], vertex.estimate[3], vertex.estimate[4],
                               vertex.estimate[5]);
    const double up_z = std::clamp((q * Eigen::Vector3d::UnitZ()).z(), -1.0, 1.0);
    *height = std::max(*height, std::abs(vertex.estimate[2]));
    *tilt = std::max(*tilt, std::acos(up_z));
  }
}

}  // namespace

int main(int argc, char** argv) {
  const std::string input = argc > 1 ? argv[1] : CAIRN_PLANAR_LOOP_FILE;
  const std::string output = argc > 2 ? argv[2] : "";

  // The user's factor is registered next to the built-ins, through the same public API.
  cairn::FactorRegistry registry;
  cairn::Status status = cairn::RegisterBuiltinFactors(&registry);
  if (status.ok()) status = cairn_examples::RegisterPlanarMotionFactor(&registry);
  if (!status.ok()) return Fail(status);

  cairn::PoseGraph graph(&registry);
  status =
      cairn::ReadGraph(input, cairn::GraphFormat::kAuto, cairn::ReadOptions(), &graph, nullptr);
  if (!status.ok()) return Fail(status);
  int planar = 0;
  for (const cairn::Factor& factor : graph.factors())
    planar += factor.tag == cairn_examples::kPlanarMotionTag;
  double height_before, tilt_before;
  OffFloor(graph, &height_before, &tilt_before);

  cairn::OptimizerSummary summary;
  status = cairn::Optimize(&graph, cairn::OptimizerOptions(), &summary);
  if (!status.ok()) return Fail(status);
  if (!output.empty()) {
    status = cairn::WriteG2o(graph, output);
    if (!status.ok()) return Fail(status);
  }
  double height_after, tilt_after;
  OffFloor(graph, &height_after, &tilt_after);

  std::printf("input            %s\n", input.c_str());
  std::printf("vertices         %d\n", summary.vertices);
  std::printf("edges            %d (%d %s)\n", summary.factors, planar,
              cairn_examples::kPlanarMotionTag);
  std::printf("chi2             %.6g -> %.6g (%d iterations, %s)\n", summary.initial_chi2,
              summary.final_chi2, summary.iterations, summary.termination.c_str());
  std::printf("max |z|          %.4f m -> %.4f m\n", height_before, height_after);
  std::printf("max tilt         %.4f rad -> %.4f rad\n", tilt_before, tilt_after);
  if (!output.empty()) std::printf("output           %s\n", output.c_str());
  return 0;
}
