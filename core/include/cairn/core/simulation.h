#ifndef CAIRN_CORE_SIMULATION_H_
#define CAIRN_CORE_SIMULATION_H_

#include <cstdint>
#include <vector>

#include "cairn/core/pose_graph.h"
#include "cairn/core/status.h"

namespace cairn {

// Simulated pose graphs with ground truth. Measurements are the true relative poses perturbed
// by zero-mean Gaussian noise applied on the right, Z = T_true * (t_noise, R(w_noise)) with
// t_noise in metres and w_noise an axis-angle in radians; information is the matching diagonal in the
// factor's error coordinates. Estimates start at the composition of the noisy odometry from
// the true first pose, as a front-end would hand them over.
constexpr int64_t kMaxSimulatedPoses = 10'000'000;

struct SimulationOptions {
  int rings = 10;            // sphere: number of stacked rings (laps); grid: unused
  int poses_per_ring = 30;   // sphere: poses per ring; grid: total poses = rings * poses_per_ring
  double radius = 10.0;      // sphere radius / grid cell size, metres
  double translation_sigma = 0.05;  // metres, per axis
  double rotation_sigma = 0.01;     // radians, per axis
  uint32_t seed = 1;
  Status Validate() const;
};

struct SimulatedGraph {
  std::vector<VertexId> ids;                  // vertex ids in trajectory order
  std::vector<std::array<double, kMaxVertexAmbientSize>> ground_truth;  // same order
};

// g2o's create_sphere idea: SE3 poses on stacked rings of a sphere, odometry between
// consecutive poses, loop closures between each pose and its neighbour one ring down.
// Uses EDGE_SE3:QUAT, which `graph`'s registry must hold; `graph` must be empty.
Status SimulateSphere(const SimulationOptions& options, PoseGraph* graph, SimulatedGraph* truth);

// A planar Manhattan-world walk: SE2 poses on a grid of `radius`-metre cells, turning by
// multiples of 90 degrees, with a loop closure whenever a pose revisits a cell (to its first
// earlier visit at least three poses back). Uses EDGE_SE2.
Status SimulateManhattan(const SimulationOptions& options, PoseGraph* graph, SimulatedGraph* truth);

}  // namespace cairn

#endif  // CAIRN_CORE_SIMULATION_H_
