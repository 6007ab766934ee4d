#include "hierarchy_impl.h"

#include <algorithm>
#include <numeric>
#include <vector>

#include <glog/logging.h>

namespace cairn {

int PoseHierarchy::Impl::RepresentedBy(int k, int n) const {
  if (k >= top()) return -1;
  const int g = levels[k].nodes[n].group;
  return g >= 0 && levels[k + 1].nodes[g].representative == n ? g : -1;
}

Status PoseHierarchy::Impl::RefineRegion(int k, const std::vector<int>& centres, int radius,
                                         const std::vector<int>& alone, int iterations,
                                         std::vector<int>* changed, HierarchyStepStats* stats) {
  changed->clear();
  Level& level = levels[k];
  std::vector<int> region;
  std::vector<int> hops;
  // Hops from the nearest centre, the nodes alone counting as at the centres' rim: a node is
  // taken in (or its count lowered, and then expanded again) by whichever reaches it first or
  // closer, so a node alone beside a centre does not cut the centre's ball short.
  std::vector<int> queue;
  const auto reach = [&](int n, int hop) {
    int& local = level.nodes[n].local;
    if (local < 0) {
      local = static_cast<int>(region.size());
      region.push_back(n);
      hops.push_back(hop);
    } else if (hop < hops[local]) {
      hops[local] = hop;
    } else {
      return;
    }
    queue.push_back(local);
  };
  for (int n : centres) reach(n, 0);
  for (int n : alone) reach(n, radius);
  for (size_t q = 0; q < queue.size(); ++q) {
    const int i = queue[q];
    if (hops[i] > radius) continue;
    for (int e : level.nodes[region[i]].edges) {
      for (int m : level.edges[e].nodes) reach(m, hops[i] + 1);
    }
  }
  internal::LocalProblem problem;
  problem.kind = kind;
  problem.held.assign(region.size(), 0);
  bool any_held = false;
  for (size_t i = 0; i < region.size(); ++i) {
    Node& node = level.nodes[region[i]];
    problem.poses.push_back(node.pose.data());
    bool hold = hops[i] > radius || node.fixed;
    const int coarse = RepresentedBy(k, region[i]);
    if (coarse >= 0) {
      node.pose = levels[k + 1].nodes[coarse].pose;
      hold = true;
    }
    problem.held[i] = hold;
    any_held = any_held || hold;
  }
  bool any_absolute = false;
  ++stamp;
  for (size_t i = 0; i < region.size(); ++i) {
    if (hops[i] > radius) continue;
    for (int e : level.nodes[region[i]].edges) {
      Edge& edge = level.edges[e];
      if (edge.stamp == stamp) continue;
      edge.stamp = stamp;
      internal::LocalFactor local;
      local.cost = edge.cost.get();
      local.loss = edge.loss.get();
      for (int m : edge.nodes) local.variables.push_back(level.nodes[m].local);
      if (std::find(local.variables.begin(), local.variables.end(), -1) != local.variables.end())
        continue;
      any_absolute = any_absolute || edge.absolute;
      problem.factors.push_back(local);
    }
  }
  for (int n : region) level.nodes[n].local = -1;
  if (!any_held && !any_absolute) problem.held[0] = 1;  // a whole free component: hold a seed
  for (size_t i = 0; i < region.size(); ++i) {
    if (!problem.held[i]) changed->push_back(region[i]);
  }
  stats->refined_vertices += k == 0 ? static_cast<int>(changed->size()) : 0;
  level.all_chi2_stale = true;
  ++version;
  if (changed->empty() || iterations == 0) return Status::Ok();
  internal::GaussNewtonResult result;
  return internal::GaussNewton(problem, iterations, options.relative_chi2_tolerance, &result);
}

Status PoseHierarchy::Impl::BuildRound(HierarchyStepStats* stats) {
  RecomputeAll(options.coarse_edge_iterations, stats);
  CAIRN_RETURN_IF_ERROR(OptimizeTop(options.build_top_level_iterations,
                                    options.relative_chi2_tolerance, /*force=*/true, stats));
  for (int k = top() - 1; k >= 0; --k) {
    std::vector<int> all(levels[k].nodes.size());
    std::iota(all.begin(), all.end(), 0);
    std::vector<int> changed;
    const Status status =
        RefineRegion(k, all, /*radius=*/0, {}, options.build_top_level_iterations, &changed, stats);
    if (!status.ok()) VLOG(1) << "Build: level " << k << " refinement: " << status.message();
  }
  return Status::Ok();
}

}  // namespace cairn
