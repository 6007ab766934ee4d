#ifndef CAIRN_TOOLKIT_TRAJECTORY_H_
#define CAIRN_TOOLKIT_TRAJECTORY_H_

#include <istream>
#include <string>
#include <vector>

#include "cairn/core/atomic_file.h"
#include "cairn/core/pose.h"
#include "cairn/core/pose_graph.h"
#include "cairn/core/status.h"
#include "cairn/core/vertex.h"

namespace cairn {

// One pose of a trajectory. `pose` maps the body frame into the world frame (p_world = q p + t,
// metres), as a vertex estimate does. `timestamp` is in seconds for TUM files; for g2o files and
// graphs it is the vertex id (so "seconds" are ids there). `id` is the vertex id (g2o, graphs)
// or the pose's 0-based order in a TUM file.
struct StampedPose {
  double timestamp = 0.0;
  VertexId id = 0;
  SE3 pose;
};

// Poses in strictly increasing timestamp order (every reader and TrajectoryFromGraph produce
// that; CheckTrajectory says whether a trajectory built in code does). SE2 poses are lifted to
// SE3: z = 0, rotation = yaw about +z.
struct Trajectory {
  std::vector<StampedPose> poses;
};

// The largest |id| a timestamp (a double) holds exactly: beyond 2^53 distinct ids collide.
constexpr VertexId kMaxExactTimestampId = VertexId{1} << 53;
// Whether `id` as a timestamp is exact.
constexpr bool IsExactTimestampId(VertexId id) {
  return id <= kMaxExactTimestampId && id >= -kMaxExactTimestampId;
}

// The graph's pose vertices in increasing id order, timestamp = id. Other vertices (landmarks,
// a plugin's variables) are no part of a trajectory and are left out.
Trajectory TrajectoryFromGraph(const PoseGraph& graph);

// What ReadTrajectory guarantees: not empty, finite values, unit quaternions (to rounding),
// strictly increasing timestamps, distinct ids.
Status CheckTrajectory(const Trajectory& trajectory);

enum class TrajectoryFormat { kAuto, kTum, kG2o };

// Parses "auto", "tum", "g2o".
Status ParseTrajectoryFormat(const std::string& name, TrajectoryFormat* format);
// "auto", "tum", "g2o".
const char* TrajectoryFormatName(TrajectoryFormat format);
// kAuto resolves by `path`'s extension: ".g2o" -> kG2o, ".tum" or ".txt" -> kTum, else an error;
// any other format passes through.
Status ResolveTrajectoryFormat(const std::string& path, TrajectoryFormat format,
                               TrajectoryFormat* resolved);

// Reads a trajectory file. Errors name "path:line: ..."; `*out` is untouched on error.
//   TUM: one pose a line, "timestamp tx ty tz qx qy qz qw" (seconds, metres, Hamilton
//        quaternion), '#' comments and blank lines skipped. Exactly 8 finite numbers a line,
//        a non-zero quaternion (renormalized as a graph's SE3 vertex is), strictly increasing
//        timestamps; id = 0-based pose order.
//   g2o: only VERTEX_SE2 and VERTEX_SE3:QUAT lines are read (edges, FIX, landmarks and any
//        other tag are ignored, so a file of vertices only is a valid ground truth, and a
//        landmark graph's trajectory is its poses); duplicate ids and ids beyond 2^53 (whose
//        timestamps would collide, IsExactTimestampId) are rejected at their line; poses
//        sorted by id, timestamp = id.
// A file without poses is an error.
Status ReadTrajectory(const std::string& path, TrajectoryFormat format, Trajectory* out);
// The same from a stream; `name` stands for the path in messages (and, with kAuto, gives the
// format by its extension).
Status ReadTrajectoryFromStream(std::istream& in, const std::string& name, TrajectoryFormat format,
                                Trajectory* out);

// Writes `trajectory` in TUM format (a header comment, then "timestamp tx ty tz qx qy qz qw"
// with shortest exactly-round-tripping numbers) through a temporary file renamed into place.
// Fails without writing if CheckTrajectory fails, so whatever is written reads back.
// With `outputs`, staged there instead (published by its Commit, cairn/core/atomic_file.h).
Status WriteTum(const std::string& path, const Trajectory& trajectory,
                AtomicFileSet* outputs = nullptr);

// A ground-truth pose matched to an estimated one (the same instant).
struct PosePair {
  StampedPose estimate;
  StampedPose groundtruth;
};

// Pairs the poses with equal ids, in the estimate's order. Fails on duplicate ids in either
// trajectory or when no id is shared.
Status AssociateById(const Trajectory& estimate, const Trajectory& groundtruth,
                     std::vector<PosePair>* pairs);

// TUM associate.py semantics: candidate pairs are those with |t_est - t_gt| <= max_difference
// (seconds; associate.py uses '<', '<=' lets 0 mean "equal stamps"); they are taken greedily
// from the smallest difference up, each pose used at most once. Pairs are returned in the
// estimate's order. Fails on a negative or non-finite max_difference, timestamps that are not
// finite and strictly increasing, or when nothing matches.
Status AssociateByTimestamp(const Trajectory& estimate, const Trajectory& groundtruth,
                            double max_difference, std::vector<PosePair>* pairs);

}  // namespace cairn

#endif  // CAIRN_TOOLKIT_TRAJECTORY_H_
