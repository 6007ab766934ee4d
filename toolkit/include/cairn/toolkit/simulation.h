#ifndef CAIRN_TOOLKIT_SIMULATION_H_
#define CAIRN_TOOLKIT_SIMULATION_H_

#include <array>
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "cairn/core/pose_graph.h"
#include "cairn/core/status.h"

namespace cairn {

// Simulated pose graphs with ground truth, for tests, benchmarks and the cairn_simulate tool.
//
// A world is a true trajectory plus the pairs of poses a loop detector would find. Measurements
// are the true relative poses perturbed by zero-mean Gaussian noise applied on the right,
// Z = T_true * (t_noise, R(w_noise)), t_noise in metres and w_noise an axis-angle in radians, per
// axis; information is the matching diagonal in the factor's error coordinates. Estimates start at
// the composition of the noisy odometry from the true first pose, as a front-end hands them over.
// Deterministic for a seed: the trajectory, the noise, the loop selection and the outliers draw
// from separate generators, so changing one option leaves the other draws as they were.
enum class World {
  kSphere,     // SE3: g2o's create_sphere, rings of poses stacked on a sphere of radius `scale`,
               // each pose closing a loop to the pose below it one ring down
  kGrid3d,     // SE3: random walk on a cubic lattice of `scale`-metre cells (quarter turns, climbs)
  kManhattan,  // SE2: city-block random walk on a square lattice of `scale`-metre cells
  kCorridor,   // SE2: a long zigzag corridor, `scale`-metre steps, never revisited: no loops
  kGarage,     // SE3: `levels` floors joined by ramps, two laps per floor, back down the ramps,
               // `scale`-metre steps
};

Status ParseWorld(const std::string& name, World* world);  // "sphere", "grid3d", ...
const char* WorldName(World world);

constexpr int64_t kMaxSimulatedPoses = 10'000'000;

struct SimulationOptions {
  World world = World::kSphere;
  int64_t pose_count = 300;
  int poses_per_ring = 0;  // sphere: poses per ring; 0 = round(sqrt(pose_count))
  int levels = 3;          // garage: floors
  // Metres: the sphere's radius, else the step (lattice cell) length; 0 = the world's default
  // (sphere 10, the others 1).
  double scale = 0.0;
  double translation_sigma = 0.05;  // metres, per axis
  double rotation_sigma = 0.01;     // radians, per axis
  double loop_probability = 1.0;    // each loop the world offers is kept with this probability
  // Fraction of all loop closures that are outliers, in [0, 1): with L kept true loops,
  // round(L * ratio / (1 - ratio)) closures join random pose pairs with a random measurement
  // (translation uniform within 10 `scale` per axis, uniformly random rotation).
  double outlier_ratio = 0.0;
  // Extra true loop closures between uniformly random pose pairs at least 2 apart in trajectory
  // order, measured from the ground truth with the same noise and information as every factor
  // (e.g. a handful of loops on the loop-free corridor, as the cycle-space benchmark uses). Drawn
  // from their own generator after the world's loops; 0 leaves the graph as without it.
  int64_t random_loop_closures = 0;
  uint32_t seed = 1;
  Status Validate() const;
  double ScaleOrDefault() const;  // `scale`, or the world's default when it is 0
};

struct SimulatedGraph {
  VertexKind kind = VertexKind::kSE3;  // kSE2 for planar worlds
  std::vector<VertexId> ids;           // vertex ids (0, 1, ...) in trajectory order
  std::vector<std::array<double, kMaxVertexAmbientSize>> ground_truth;  // same order
  size_t odometry_factors = 0;          // factors [0, odometry_factors) join consecutive poses
  size_t loop_closures = 0;             // true loop closures, after them
  std::vector<size_t> outlier_factors;  // indices into graph.factors() of the outliers, last
};

// Fills the empty `graph` (whose registry must hold EDGE_SE2 for planar worlds, EDGE_SE3:QUAT
// otherwise) and, when non-null, `truth`. On error both are untouched.
Status Simulate(const SimulationOptions& options, PoseGraph* graph, SimulatedGraph* truth);

// Wrong loop closures, as a failing place recognizer makes them: each joins a random pair of
// vertices at least two apart in vertices() order with a random relative pose (translation
// uniform within `reach` metres per axis; rotation uniform: a random heading for SE2, a uniformly
// random quaternion for SE3) and the information of a randomly chosen existing factor of the
// relative-pose tag for that vertex kind (EDGE_SE2 / EDGE_SE3:QUAT). The vertices must all be of
// one kind.
struct OutlierOptions {
  int64_t count = 0;
  double reach = 10.0;  // metres
  uint32_t seed = 1;
  // Group outliers (perceptual aliasing): closures come in groups of a size drawn from
  // [min_group, max_group], each group joining g consecutive poses at one random place with g
  // at another by one wrong relative pose W between the places (Z_k = D(i, i+k)^-1 W D(j, j+k),
  // D the estimates' relative poses), so a group is consistent with itself along the
  // estimates. 1 and 1: independent closures between random pose pairs.
  int min_group = 1;
  int max_group = 1;
};

// Appends options.count outliers to `graph` and their indices into graph->factors() to
// `indices` (may be null). Fails without changing anything on a count above kMaxSimulatedPoses
// (an outlier_ratio near 1 asks for that many), group sizes outside 1 <= min_group <= max_group
// <= 100 or too large for the graph, a graph with fewer than three vertices, mixed vertex kinds
// or no relative-pose factor to take an information matrix from.
Status PlantOutlierLoopClosures(const OutlierOptions& options, PoseGraph* graph,
                                std::vector<size_t>* indices);

// The ground truth as a graph of vertices only (same ids and kinds as the simulated graph), e.g.
// to write it as a g2o file. `registry` is the one the simulated graph used.
Status GroundTruthGraph(const SimulatedGraph& truth, const FactorRegistry* registry,
                        PoseGraph* out);

// True for the worlds whose poses are SE2.
bool IsPlanarWorld(World world);

}  // namespace cairn

#endif  // CAIRN_TOOLKIT_SIMULATION_H_
