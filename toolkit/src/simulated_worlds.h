#ifndef CAIRN_TOOLKIT_SRC_SIMULATED_WORLDS_H_
#define CAIRN_TOOLKIT_SRC_SIMULATED_WORLDS_H_

#include <cstdint>
#include <utility>
#include <vector>

#include "cairn/core/pose.h"
#include "cairn/core/status.h"
#include "cairn/toolkit/simulation.h"

namespace cairn {
namespace internal {

// The noise-free part of a simulated world: the true trajectory and the loops a detector finds.
struct WorldPath {
  std::vector<SE3> poses;                          // planar worlds: z = 0, rotation about z only
  std::vector<std::pair<int64_t, int64_t>> loops;  // (earlier, later) indices into `poses`
};

// Generates options.world's path; the walk draws only from `seed` (not the noise generators).
// Returns an error when the world cannot hold options.pose_count poses (e.g. a garage too small
// for its floors).
Status GenerateWorldPath(const SimulationOptions& options, uint32_t seed, WorldPath* path);

// For each pose, the nearest earlier pose at least `min_gap` indices back and closer than
// `radius` metres (ties to the earliest), as a place-recognition front-end would report.
std::vector<std::pair<int64_t, int64_t>> ProximityLoops(const std::vector<SE3>& poses,
                                                        double radius, int64_t min_gap);

}  // namespace internal
}  // namespace cairn

#endif  // CAIRN_TOOLKIT_SRC_SIMULATED_WORLDS_H_
