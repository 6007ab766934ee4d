#include "simulated_worlds.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <random>
#include <string>
#include <tuple>

namespace cairn {
namespace internal {
namespace {

// Poses closer than this fraction of a step count as the same place for loop detection.
constexpr double kSamePlaceFraction = 0.5;
// A loop must reach back at least this many poses (odometry already joins neighbours).
constexpr int64_t kMinLoopGap = 3;
// Garage: steps per ramp and floor height in steps.
constexpr int kRampSteps = 12;
constexpr double kFloorHeightSteps = 3.0;

// Body frame: x forward, z up. `pitch` > 0 is nose up.
SE3 HeadingPose(const Eigen::Vector3d& position, double yaw, double pitch = 0.0) {
  const Eigen::Quaterniond rotation(Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) *
                                    Eigen::AngleAxisd(-pitch, Eigen::Vector3d::UnitY()));
  return SE3(position, rotation);
}

void SpherePath(const SimulationOptions& options, WorldPath* path) {
  const int64_t count = options.pose_count;
  const int64_t n = options.poses_per_ring > 0
                        ? options.poses_per_ring
                        : std::max<int64_t>(2, std::llround(std::sqrt(static_cast<double>(count))));
  const double radius = options.ScaleOrDefault();
  for (int64_t k = 0; k < count; ++k) {
    // A spiral from the south to the north pole: one lap per ring.
    const double yaw = 2.0 * M_PI * static_cast<double>(k % n) / static_cast<double>(n);
    const double elevation = -M_PI / 2 + M_PI * (k + 0.5 * n) / static_cast<double>(count + n);
    const Eigen::Vector3d position =
        radius * Eigen::Vector3d(std::cos(elevation) * std::cos(yaw),
                                 std::cos(elevation) * std::sin(yaw), std::sin(elevation));
    // Heading along the ring, tilted with the surface.
    const Eigen::Quaterniond rotation(Eigen::AngleAxisd(yaw + M_PI / 2, Eigen::Vector3d::UnitZ()) *
                                      Eigen::AngleAxisd(elevation, Eigen::Vector3d::UnitX()));
    path->poses.emplace_back(position, rotation);
    if (k >= n) path->loops.emplace_back(k - n, k);
  }
}

// A random walk on a lattice bounded to a box so it keeps revisiting cells: mostly straight,
// quarter turns, and (in 3D) climbs or descents of one cell keeping the heading. Each pose
// carries the heading it leaves its cell with; at the box's wall the walk turns around.
void LatticeWalkPath(const SimulationOptions& options, bool three_d, uint32_t seed,
                     WorldPath* path) {
  const int64_t count = options.pose_count;
  const double cell = options.ScaleOrDefault();
  const double per_axis = three_d ? std::cbrt(static_cast<double>(count)) / 2.5
                                  : std::sqrt(static_cast<double>(count)) / 3.0;
  const int64_t half_extent = std::max<int64_t>(2, static_cast<int64_t>(per_axis));
  std::mt19937 walk(seed);
  std::uniform_int_distribution<int> move(0, 7);
  int64_t x = 0, y = 0, z = 0;
  int heading = 0;  // quarter turns about z
  const auto outside = [&](int64_t value) { return value < -half_extent || value > half_extent; };
  for (int64_t k = 0; k < count; ++k) {
    const int choice = move(walk);
    int64_t dz = 0;
    if (choice == 4) heading = (heading + 1) % 4;
    if (choice == 5) heading = (heading + 3) % 4;
    if (three_d && choice == 6) dz = 1;
    if (three_d && choice == 7) dz = -1;
    if (outside(z + dz)) dz = -dz;
    path->poses.push_back(HeadingPose(cell * Eigen::Vector3d(x, y, z), heading * M_PI / 2));
    if (dz != 0) {
      z += dz;
      continue;
    }
    int64_t nx = x + (heading == 0) - (heading == 2), ny = y + (heading == 1) - (heading == 3);
    if (outside(nx) || outside(ny)) {
      heading = (heading + 2) % 4;
      path->poses.back() = HeadingPose(cell * Eigen::Vector3d(x, y, z), heading * M_PI / 2);
      nx = x + (heading == 0) - (heading == 2);
      ny = y + (heading == 1) - (heading == 3);
    }
    x = nx;
    y = ny;
  }
  path->loops = ProximityLoops(path->poses, kSamePlaceFraction * cell, kMinLoopGap);
}

// Walks straight segments; each step's pose faces the direction it moved in.
class Turtle {
 public:
  Turtle(double step, WorldPath* path) : step_(step), path_(path) {
    path_->poses.push_back(HeadingPose(position_, 0.0));
  }
  void Walk(double yaw, int64_t steps, double climb_per_step = 0.0) {
    const double pitch = std::atan2(climb_per_step, 1.0);
    for (int64_t i = 0; i < steps; ++i) {
      position_ += step_ * Eigen::Vector3d(std::cos(yaw), std::sin(yaw), climb_per_step);
      path_->poses.push_back(HeadingPose(position_, yaw, pitch));
    }
  }

 private:
  double step_;
  WorldPath* path_;
  Eigen::Vector3d position_ = Eigen::Vector3d::Zero();
};

// Alternating +x / +y segments of random length: progress in both, so no place is revisited.
void CorridorPath(const SimulationOptions& options, uint32_t seed, WorldPath* path) {
  std::mt19937 walk(seed);
  std::uniform_int_distribution<int64_t> segment(10, 40);
  Turtle turtle(options.ScaleOrDefault(), path);
  for (int64_t left = options.pose_count - 1, side = 0; left > 0; ++side) {
    const int64_t steps = std::min(left, segment(walk));
    turtle.Walk(side % 2 == 0 ? 0.0 : M_PI / 2, steps);
    left -= steps;
  }
}

// Floors of rectangular laps (3:1), two laps on each, joined by straight ramps of kRampSteps
// climbing one floor; from the top floor the path drives back down all ramps (revisiting them,
// which ties the floors together) and spends the poses left over on ground-floor laps.
Status GaragePath(const SimulationOptions& options, WorldPath* path) {
  const int64_t floors = options.levels;
  const int64_t ramp_poses = 2 * (floors - 1) * kRampSteps;  // up and back down
  const int64_t lap = (options.pose_count - 1 - ramp_poses) / (2 * floors);
  const int64_t half_lap = lap / 2;
  const int64_t width = std::max<int64_t>(1, std::llround(0.75 * static_cast<double>(half_lap)));
  const int64_t depth = half_lap - width;
  if (depth < 1) {
    return Status::InvalidArgument("garage of " + std::to_string(floors) +
                                   " floors needs at least " +
                                   std::to_string(1 + ramp_poses + floors * 2 * 4) +
                                   " poses, got " + std::to_string(options.pose_count));
  }
  const double climb = kFloorHeightSteps / kRampSteps;  // per step, in steps
  Turtle turtle(options.ScaleOrDefault(), path);
  const auto lap_sides =
      [&](int64_t budget) {  // walks the floor's lap sides, at most `budget` poses
        const double yaws[4] = {0.0, M_PI / 2, M_PI, -M_PI / 2};
        const int64_t lengths[4] = {width, depth, width, depth};
        for (int side = 0; budget > 0; side = (side + 1) % 4) {
          const int64_t steps = std::min(budget, lengths[side]);
          turtle.Walk(yaws[side], steps);
          budget -= steps;
        }
      };
  for (int64_t floor = 0; floor < floors; ++floor) {
    if (floor > 0) turtle.Walk(0.0, kRampSteps, climb);
    lap_sides(4 * half_lap);
  }
  turtle.Walk(M_PI, (floors - 1) * kRampSteps, -climb);
  lap_sides(options.pose_count - static_cast<int64_t>(path->poses.size()));
  path->loops =
      ProximityLoops(path->poses, kSamePlaceFraction * options.ScaleOrDefault(), kMinLoopGap);
  return Status::Ok();
}

}  // namespace

std::vector<std::pair<int64_t, int64_t>> ProximityLoops(const std::vector<SE3>& poses,
                                                        double radius, int64_t min_gap) {
  using Cell = std::tuple<int64_t, int64_t, int64_t>;
  const auto cell_of = [radius](const Eigen::Vector3d& p) {
    return Cell(static_cast<int64_t>(std::floor(p.x() / radius)),
                static_cast<int64_t>(std::floor(p.y() / radius)),
                static_cast<int64_t>(std::floor(p.z() / radius)));
  };
  std::map<Cell, std::vector<int64_t>> cells;  // poses at least min_gap back, by cell
  std::vector<std::pair<int64_t, int64_t>> loops;
  const int64_t count = static_cast<int64_t>(poses.size());
  for (int64_t k = 0; k < count; ++k) {
    if (k >= min_gap) cells[cell_of(poses[k - min_gap].t)].push_back(k - min_gap);
    const auto [cx, cy, cz] = cell_of(poses[k].t);
    int64_t best = -1;
    double best_distance = radius;
    for (int64_t dx = -1; dx <= 1; ++dx) {
      for (int64_t dy = -1; dy <= 1; ++dy) {
        for (int64_t dz = -1; dz <= 1; ++dz) {
          const auto found = cells.find(Cell(cx + dx, cy + dy, cz + dz));
          if (found == cells.end()) continue;
          for (int64_t j : found->second) {
            const double distance = (poses[j].t - poses[k].t).norm();
            if (distance < best_distance || (distance == best_distance && best >= 0 && j < best)) {
              best = j;
              best_distance = distance;
            }
          }
        }
      }
    }
    if (best >= 0) loops.emplace_back(best, k);
  }
  return loops;
}

Status GenerateWorldPath(const SimulationOptions& options, uint32_t seed, WorldPath* path) {
  WorldPath generated;
  switch (options.world) {
    case World::kSphere:
      SpherePath(options, &generated);
      break;
    case World::kGrid3d:
      LatticeWalkPath(options, /*three_d=*/true, seed, &generated);
      break;
    case World::kManhattan:
      LatticeWalkPath(options, /*three_d=*/false, seed, &generated);
      break;
    case World::kCorridor:
      CorridorPath(options, seed, &generated);
      break;
    case World::kGarage:
      CAIRN_RETURN_IF_ERROR(GaragePath(options, &generated));
      break;
  }
  *path = std::move(generated);
  return Status::Ok();
}

}  // namespace internal
}  // namespace cairn
