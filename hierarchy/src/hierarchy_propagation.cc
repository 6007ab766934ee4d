#include "hierarchy_impl.h"

#include <algorithm>
#include <cmath>
#include <deque>
#include <numeric>
#include <vector>

#include <glog/logging.h>
#include <Eigen/Geometry>

#include "cairn/core/pose.h"

namespace cairn {
namespace {

using Pose = internal::LevelPose;

SE2 ToSE2(const Pose& p) { return SE2::FromArray(p.data()); }
SE3 ToSE3(const Pose& p) { return SE3::FromArray(p.data()); }

// Translation distance (m) and rotation angle (rad) between two poses.
void PoseDifference(VertexKind kind, const Pose& a, const Pose& b, double* translation,
                    double* rotation) {
  if (kind == VertexKind::kSE2) {
    *translation = std::hypot(a[0] - b[0], a[1] - b[1]);
    *rotation = std::abs(WrapAngle(a[2] - b[2]));
    return;
  }
  *translation = std::sqrt((a[0] - b[0]) * (a[0] - b[0]) + (a[1] - b[1]) * (a[1] - b[1]) +
                           (a[2] - b[2]) * (a[2] - b[2]));
  const Eigen::Quaterniond d = ToSE3(a).q * ToSE3(b).q.conjugate();
  *rotation = 2.0 * std::atan2(d.vec().norm(), std::abs(d.w()));
}

}  // namespace

void PoseHierarchy::Impl::MoveGroup(int k, int g, std::vector<int>* moved,
                                    HierarchyStepStats* stats) {
  Level& up = levels[k];
  Level& low = levels[k - 1];
  const Node& coarse = up.nodes[g];
  const Pose& rep = low.nodes[coarse.representative].pose;
  if (kind == VertexKind::kSE2) {
    const SE2 correction = ToSE2(coarse.pose) * ToSE2(rep).Inverse();
    for (int m : coarse.members)
      (correction * ToSE2(low.nodes[m].pose)).ToArray(low.nodes[m].pose.data());
  } else {
    const SE3 correction = ToSE3(coarse.pose) * ToSE3(rep).Inverse();
    for (int m : coarse.members)
      (correction * ToSE3(low.nodes[m].pose)).ToArray(low.nodes[m].pose.data());
  }
  low.all_chi2_stale = true;
  ++stats->groups_moved;
  if (k == 1) stats->level0_vertices_moved += static_cast<int>(coarse.members.size());
  moved->insert(moved->end(), coarse.members.begin(), coarse.members.end());
}

void PoseHierarchy::Impl::QueueAndTakeSeeds(int k, const std::vector<int>& moved, int budget,
                                            std::vector<int>* seeds) {
  if (refine_backlog.size() < levels.size()) {
    refine_backlog.resize(levels.size());
    in_backlog.resize(levels.size());
  }
  std::deque<int>& backlog = refine_backlog[k];
  std::vector<char>& flag = in_backlog[k];
  flag.resize(levels[k].nodes.size(), 0);
  for (int n : moved) {
    if (flag[n]) continue;
    flag[n] = 1;
    backlog.push_back(n);
  }
  while (!backlog.empty() && (budget == 0 || static_cast<int>(seeds->size()) < budget)) {
    const int n = backlog.front();
    backlog.pop_front();
    flag[n] = 0;
    seeds->push_back(n);
  }
}

void PoseHierarchy::Impl::Propagate(const std::vector<int>& new_nodes, bool refine, int seed_budget,
                                    HierarchyStepStats* stats) {
  if (top() == 0) return;
  std::vector<std::vector<int>> new_at(levels.size());
  for (int n : new_nodes) {
    int node = n;
    for (int k = 0; k < top() && node >= 0; ++k) {
      new_at[k].push_back(node);
      node = levels[k].nodes[node].group;
    }
  }
  std::vector<int> candidates(levels[top()].nodes.size());
  std::iota(candidates.begin(), candidates.end(), 0);
  for (int k = top(); k >= 1; --k) {
    std::vector<int> moved;
    for (int g : candidates) {
      const Node& coarse = levels[k].nodes[g];
      double translation = 0.0, rotation = 0.0;
      PoseDifference(kind, coarse.pose, levels[k - 1].nodes[coarse.representative].pose,
                     &translation, &rotation);
      if (translation > options.propagation_translation ||
          rotation > options.propagation_rotation) {
        MoveGroup(k, g, &moved, stats);
      }
    }
    if (refine && options.online_refine_iterations > 0) {
      // The new vertices' region (online_refine_radius hops around their ancestors) and, from
      // refine_moved_from_level up, the moved nodes, each alone with its neighbours held.
      std::vector<int> moved_seeds;
      if (k - 1 >= options.refine_moved_from_level)
        QueueAndTakeSeeds(k - 1, moved, seed_budget, &moved_seeds);
      std::vector<int> changed;
      if (!new_at[k - 1].empty() || !moved_seeds.empty()) {
        const Status status =
            RefineRegion(k - 1, new_at[k - 1], options.online_refine_radius, moved_seeds,
                         options.online_refine_iterations, &changed, stats);
        if (!status.ok()) VLOG(1) << "level " << k - 1 << " refinement: " << status.message();
      }
      moved.insert(moved.end(), changed.begin(), changed.end());
      std::sort(moved.begin(), moved.end());
      moved.erase(std::unique(moved.begin(), moved.end()), moved.end());
    }
    candidates.swap(moved);
  }
  ++version;
}

}  // namespace cairn
