// Trajectories: reading TUM and g2o-vertex files, writing TUM, associating an estimate with a
// ground truth. Poses are validated and quaternions renormalized through PoseGraph::AddVertex
// on the built-in pose variable types (an SE3 vertex's layout [x y z qx qy qz qw] is a TUM
// line's after the timestamp), so a trajectory pose obeys exactly the rules a graph vertex does.
#include "cairn/toolkit/trajectory.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <functional>
#include <limits>
#include <queue>
#include <string>
#include <string_view>
#include <tuple>
#include <unordered_map>
#include <utility>

#include "cairn/core/atomic_file.h"
#include "cairn/core/enum_names.h"
#include "cairn/core/factor_registry.h"
#include "cairn/core/g2o_vertex.h"
#include "cairn/core/text_fields.h"
#include "cairn/core/variable_type.h"
#include "cairn/factors/pose_variables.h"

namespace cairn {
namespace {

constexpr int kTumFields = 8;  // timestamp tx ty tz qx qy qz qw

bool EndsWith(const std::string& text, const std::string& suffix) {
  return text.size() >= suffix.size() &&
         text.compare(text.size() - suffix.size(), suffix.size(), suffix) == 0;
}

std::string At(const std::string& path, int line) { return path + ":" + std::to_string(line); }

// The pose variable types only: g2o vertex lines of other types are no trajectory's.
const FactorRegistry& PoseTypes() {
  static const FactorRegistry* registry = [] {
    auto* types = new FactorRegistry;
    // Two fresh tags: cannot fail.
    (void)types->Register(PoseSE2VariableType());
    (void)types->Register(PoseSE3VariableType());
    return types;
  }();
  return *registry;
}

StampedPose FromVertex(const Vertex& vertex) {
  StampedPose stamped;
  stamped.id = vertex.id;
  stamped.timestamp = static_cast<double>(vertex.id);
  if (IsPoseOfKind(vertex, VertexKind::kSE3)) {
    stamped.pose = SE3::FromArray(vertex.estimate.data());
  } else {
    const double* xyt = vertex.estimate.data();
    stamped.pose = SE3(Eigen::Vector3d(xyt[0], xyt[1], 0.0),
                       Eigen::Quaterniond(Eigen::AngleAxisd(xyt[2], Eigen::Vector3d::UnitZ())));
  }
  return stamped;
}

// TUM: each line's pose goes through an SE3 vertex (id = pose order) for its checks.
Status ReadTum(std::istream& in, const std::string& path, Trajectory* out) {
  PoseGraph graph(&PoseTypes());
  std::vector<double> timestamps;
  const auto read_line = [&](int line, const std::vector<std::string_view>& fields,
                             const std::string&) {
    if (fields.size() != kTumFields) {
      return Status::InvalidArgument(At(path, line) +
                                     ": expected 8 fields (timestamp tx ty tz "
                                     "qx qy qz qw), got " +
                                     std::to_string(fields.size()));
    }
    double values[kTumFields];
    for (int i = 0; i < kTumFields; ++i) {
      CAIRN_RETURN_IF_ERROR(ParseFiniteDouble(fields[i], &values[i]).WithPrefix(At(path, line)));
    }
    if (!timestamps.empty() && !(values[0] > timestamps.back())) {
      return Status::InvalidArgument(At(path, line) + ": timestamp " + std::string(fields[0]) +
                                     " is not after the previous one (" +
                                     FormatDouble(timestamps.back()) + ")");
    }
    // The values are finite and the id is new: only the quaternion can be refused.
    const VertexId id = static_cast<VertexId>(timestamps.size());
    if (!graph.AddVertex(id, VertexKind::kSE3, values + 1).ok()) {
      return Status::InvalidArgument(At(path, line) +
                                     ": quaternion (qx qy qz qw) is zero or not normalizable");
    }
    timestamps.push_back(values[0]);
    return Status::Ok();
  };
  CAIRN_RETURN_IF_ERROR(ForEachDataLine(in, path, read_line));
  if (timestamps.empty()) return Status::InvalidArgument(path + ": no poses in the file");
  Trajectory trajectory;
  for (size_t i = 0; i < timestamps.size(); ++i) {
    trajectory.poses.push_back(FromVertex(graph.vertices()[i]));
    trajectory.poses.back().timestamp = timestamps[i];
  }
  *out = std::move(trajectory);
  return Status::Ok();
}

// g2o: pose vertex lines only, dispatched through the pose types' registry, into a graph
// without factors (duplicates, non-finite values).
Status ReadG2oVertices(std::istream& in, const std::string& path, Trajectory* out) {
  PoseGraph graph(&PoseTypes());
  const auto read_line = [&](int line, const std::vector<std::string_view>& fields,
                             const std::string&) {
    const VariableType* type = PoseTypes().FindVariable(fields[0]);
    if (type == nullptr) return Status::Ok();  // not a pose vertex line
    const std::string location = Location(path, line, fields[0]);
    Vertex vertex;
    CAIRN_RETURN_IF_ERROR(
        ParseG2oVertex(*type, {fields.begin() + 1, fields.end()}, &vertex).WithPrefix(location));
    if (graph.FindVertex(vertex.id) != nullptr) {
      return Status::InvalidArgument(location + ": duplicate vertex id " +
                                     std::to_string(vertex.id));
    }
    if (!IsExactTimestampId(vertex.id)) {
      return Status::InvalidArgument(location + ": vertex id " + std::to_string(vertex.id) +
                                     " is beyond 2^53, where its timestamp (the id as a double) "
                                     "would equal other ids'");
    }
    return graph.AddVertex(std::move(vertex)).WithPrefix(location);
  };
  CAIRN_RETURN_IF_ERROR(ForEachDataLine(in, path, read_line));
  if (graph.vertices().empty()) {
    return Status::InvalidArgument(path + ": no VERTEX_SE2 or VERTEX_SE3:QUAT lines");
  }
  *out = TrajectoryFromGraph(graph);
  return Status::Ok();
}

Status CheckIncreasingTimestamps(const Trajectory& trajectory, const char* which) {
  for (size_t i = 0; i < trajectory.poses.size(); ++i) {
    const double stamp = trajectory.poses[i].timestamp;
    if (!std::isfinite(stamp)) {
      return Status::InvalidArgument(std::string(which) + " pose " + std::to_string(i) +
                                     ": timestamp is not finite");
    }
    if (i > 0 && !(stamp > trajectory.poses[i - 1].timestamp)) {
      return Status::InvalidArgument(std::string(which) + " pose " + std::to_string(i) +
                                     ": timestamp " + FormatDouble(stamp) +
                                     " is not after the previous one");
    }
  }
  return Status::Ok();
}

}  // namespace

Trajectory TrajectoryFromGraph(const PoseGraph& graph) {
  std::vector<const Vertex*> vertices;
  VertexKind kind;
  for (const Vertex& vertex : graph.vertices()) {
    if (PoseKindOfTag(vertex.tag, &kind)) vertices.push_back(&vertex);
  }
  std::sort(vertices.begin(), vertices.end(),
            [](const Vertex* a, const Vertex* b) { return a->id < b->id; });
  Trajectory trajectory;
  for (const Vertex* vertex : vertices) trajectory.poses.push_back(FromVertex(*vertex));
  return trajectory;
}

Status CheckTrajectory(const Trajectory& trajectory) {
  if (trajectory.poses.empty()) return Status::InvalidArgument("trajectory has no poses");
  CAIRN_RETURN_IF_ERROR(CheckIncreasingTimestamps(trajectory, "trajectory"));
  std::unordered_map<VertexId, size_t> seen;
  for (size_t i = 0; i < trajectory.poses.size(); ++i) {
    const StampedPose& stamped = trajectory.poses[i];
    const std::string where = "trajectory pose " + std::to_string(i);
    if (!seen.emplace(stamped.id, i).second) {
      return Status::InvalidArgument(where + ": duplicate id " + std::to_string(stamped.id));
    }
    if (!stamped.pose.t.allFinite() || !stamped.pose.q.coeffs().allFinite()) {
      return Status::InvalidArgument(where + ": pose is not finite");
    }
    if (std::abs(stamped.pose.q.norm() - 1.0) > 1e-9) {
      return Status::InvalidArgument(where + ": quaternion is not unit-norm");
    }
  }
  return Status::Ok();
}

constexpr internal::EnumName<TrajectoryFormat> kTrajectoryFormatNames[] = {
    {TrajectoryFormat::kAuto, "auto"},
    {TrajectoryFormat::kTum, "tum"},
    {TrajectoryFormat::kG2o, "g2o"}};

CAIRN_ENUM_NAME_FUNCTIONS(TrajectoryFormat, kTrajectoryFormatNames, "trajectory format",
                          ParseTrajectoryFormat, TrajectoryFormatName)

Status ResolveTrajectoryFormat(const std::string& path, TrajectoryFormat format,
                               TrajectoryFormat* resolved) {
  if (format != TrajectoryFormat::kAuto) {
    *resolved = format;
  } else if (EndsWith(path, ".g2o")) {
    *resolved = TrajectoryFormat::kG2o;
  } else if (EndsWith(path, ".tum") || EndsWith(path, ".txt")) {
    *resolved = TrajectoryFormat::kTum;
  } else {
    return Status::InvalidArgument(path +
                                   ": cannot tell the trajectory format from the "
                                   "extension (.g2o, .tum or .txt); give it explicitly");
  }
  return Status::Ok();
}

Status ReadTrajectoryFromStream(std::istream& in, const std::string& name, TrajectoryFormat format,
                                Trajectory* out) {
  TrajectoryFormat resolved;
  CAIRN_RETURN_IF_ERROR(ResolveTrajectoryFormat(name, format, &resolved));
  return resolved == TrajectoryFormat::kTum ? ReadTum(in, name, out)
                                            : ReadG2oVertices(in, name, out);
}

Status ReadTrajectory(const std::string& path, TrajectoryFormat format, Trajectory* out) {
  TrajectoryFormat resolved;
  CAIRN_RETURN_IF_ERROR(ResolveTrajectoryFormat(path, format, &resolved));
  std::ifstream in(path);
  if (!in) return Status::NotFound(path + ": cannot open for reading");
  return ReadTrajectoryFromStream(in, path, resolved, out);
}

Status WriteTum(const std::string& path, const Trajectory& trajectory, AtomicFileSet* outputs) {
  CAIRN_RETURN_IF_ERROR(CheckTrajectory(trajectory).WithPrefix(path));
  std::string content = "# timestamp tx ty tz qx qy qz qw\n";
  for (const StampedPose& stamped : trajectory.poses) {
    content += FormatDouble(stamped.timestamp);
    for (int i = 0; i < 3; ++i) content += ' ' + FormatDouble(stamped.pose.t[i]);
    for (int i = 0; i < 4; ++i) content += ' ' + FormatDouble(stamped.pose.q.coeffs()[i]);
    content += '\n';
  }
  return WriteOrStage(outputs, path, content);
}

Status AssociateById(const Trajectory& estimate, const Trajectory& groundtruth,
                     std::vector<PosePair>* pairs) {
  std::unordered_map<VertexId, size_t> groundtruth_index;
  for (size_t j = 0; j < groundtruth.poses.size(); ++j) {
    if (!groundtruth_index.emplace(groundtruth.poses[j].id, j).second) {
      return Status::InvalidArgument("ground truth has id " +
                                     std::to_string(groundtruth.poses[j].id) + " twice");
    }
  }
  std::unordered_map<VertexId, size_t> estimate_index;
  std::vector<PosePair> matched;
  for (size_t i = 0; i < estimate.poses.size(); ++i) {
    const StampedPose& stamped = estimate.poses[i];
    if (!estimate_index.emplace(stamped.id, i).second) {
      return Status::InvalidArgument("estimate has id " + std::to_string(stamped.id) + " twice");
    }
    const auto found = groundtruth_index.find(stamped.id);
    if (found != groundtruth_index.end()) {
      matched.push_back({stamped, groundtruth.poses[found->second]});
    }
  }
  if (matched.empty()) {
    return Status::InvalidArgument(
        "no id is shared by the estimate (" + std::to_string(estimate.poses.size()) +
        " poses) and the ground truth (" + std::to_string(groundtruth.poses.size()) + " poses)");
  }
  *pairs = std::move(matched);
  return Status::Ok();
}

Status AssociateByTimestamp(const Trajectory& estimate, const Trajectory& groundtruth,
                            double max_difference, std::vector<PosePair>* pairs) {
  if (!std::isfinite(max_difference) || max_difference < 0.0) {
    return Status::InvalidArgument("max time difference must be finite and >= 0, got " +
                                   FormatDouble(max_difference));
  }
  CAIRN_RETURN_IF_ERROR(CheckIncreasingTimestamps(estimate, "estimate"));
  CAIRN_RETURN_IF_ERROR(CheckIncreasingTimestamps(groundtruth, "ground truth"));
  // Greedy from the smallest difference up, ties by estimate index then ground-truth index, in
  // O((N + M) log(N + M)) time and O(N + M) memory instead of listing every pair within the
  // window (all N x M for a wide one). Merge both stamp sequences; the smallest remaining pair
  // is always adjacent in the merged order of the poses still unmatched (a pose between two
  // others is strictly closer to one of them: stamps increase strictly on each side), and a
  // match only joins its two neighbours, so a heap of adjacent cross pairs yields the sequence
  // of taking every pair in (difference, i, j) order (exactly where the differences are exact,
  // e.g. stamps within a factor 2 of each other; elsewhere a tie made by rounding may differ).
  const std::vector<StampedPose>& est = estimate.poses;
  const std::vector<StampedPose>& gt = groundtruth.poses;
  struct Node {
    double stamp;
    size_t index;
    bool is_estimate;
  };
  std::vector<Node> merged;
  merged.reserve(est.size() + gt.size());
  for (size_t i = 0, j = 0; i < est.size() || j < gt.size();) {
    if (j == gt.size() || (i < est.size() && est[i].timestamp <= gt[j].timestamp)) {
      merged.push_back({est[i].timestamp, i, true});
      ++i;
    } else {
      merged.push_back({gt[j].timestamp, j, false});
      ++j;
    }
  }
  const int count = static_cast<int>(merged.size());
  std::vector<int> previous(count), next(count);
  for (int k = 0; k < count; ++k) {
    previous[k] = k - 1;
    next[k] = k + 1 < count ? k + 1 : -1;
  }
  // (difference, estimate index, ground-truth index, left node, right node), smallest first.
  using Candidate = std::tuple<double, size_t, size_t, int, int>;
  std::priority_queue<Candidate, std::vector<Candidate>, std::greater<Candidate>> heap;
  const auto push = [&](int left, int right) {
    if (left < 0 || right < 0 || merged[left].is_estimate == merged[right].is_estimate) return;
    const Node& e = merged[left].is_estimate ? merged[left] : merged[right];
    const Node& g = merged[left].is_estimate ? merged[right] : merged[left];
    const double difference = std::abs(e.stamp - g.stamp);
    if (difference <= max_difference) heap.emplace(difference, e.index, g.index, left, right);
  };
  for (int k = 0; k + 1 < count; ++k) push(k, k + 1);
  std::vector<int> match_of_estimate(est.size(), -1);
  std::vector<bool> matched_node(count, false);
  while (!heap.empty()) {
    const auto [difference, i, j, left, right] = heap.top();
    heap.pop();
    if (matched_node[left] || matched_node[right]) continue;
    match_of_estimate[i] = static_cast<int>(j);
    matched_node[left] = matched_node[right] = true;
    const int before = previous[left], after = next[right];
    if (before >= 0) next[before] = after;
    if (after >= 0) previous[after] = before;
    push(before, after);
  }
  std::vector<PosePair> matched;
  for (size_t i = 0; i < estimate.poses.size(); ++i) {
    if (match_of_estimate[i] >= 0) matched.push_back({estimate.poses[i], gt[match_of_estimate[i]]});
  }
  if (matched.empty()) {
    return Status::InvalidArgument(
        "no estimate timestamp is within " + FormatDouble(max_difference) +
        " s of a ground-truth timestamp (estimate " +
        (estimate.poses.empty() ? std::string("empty")
                                : FormatDouble(estimate.poses.front().timestamp) + ".." +
                                      FormatDouble(estimate.poses.back().timestamp)) +
        ", ground truth " +
        (gt.empty()
             ? std::string("empty")
             : FormatDouble(gt.front().timestamp) + ".." + FormatDouble(gt.back().timestamp)) +
        ")");
  }
  *pairs = std::move(matched);
  return Status::Ok();
}

}  // namespace cairn
