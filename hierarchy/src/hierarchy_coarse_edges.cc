#include "hierarchy_impl.h"

#include <algorithm>
#include <memory>
#include <set>
#include <utility>
#include <vector>

#include <glog/logging.h>

#include "cairn/core/robust_kernel.h"

#include "coarse_edge_solver.h"
#include "coarse_factor_divergence.h"

namespace cairn {

bool PoseHierarchy::Impl::MovedBeyondChangeThreshold(const Factor& before,
                                                     const Factor& now) const {
  if (options.coarse_factor_change <= 0.0) return true;
  double divergence = 0.0;
  const Status status = internal::CoarseFactorDivergence(*registry, before, now, &divergence);
  return !status.ok() || divergence > options.coarse_factor_change;
}

std::vector<int> PoseHierarchy::Impl::RecomputePairs(int k,
                                                     const std::set<std::pair<int, int>>& pairs,
                                                     HierarchyStepStats* stats) {
  Level& up = levels[k + 1];
  std::vector<int> changed_up;
  for (const auto& [a, b] : pairs) {
    Factor factor;
    std::unique_ptr<ceres::CostFunction> cost;
    const Status status = ComputePair(k, a, b, options.coarse_edge_iterations, &factor, &cost);
    if (!status.ok()) {
      VLOG(1) << "level " << k + 1 << ": no coarse factor " << up.nodes[a].id << "-"
              << up.nodes[b].id << ": " << status.message();
      continue;
    }
    ++stats->coarse_edges_recomputed;
    std::unique_ptr<ceres::LossFunction> loss = MakeLossFunction(factor.robust);
    auto it = up.pair_edge.find({a, b});
    int e;
    if (it != up.pair_edge.end()) {
      e = it->second;
      Edge& edge = up.edges[e];
      edge.factor = std::move(factor);
      edge.cost = std::move(cost);
      edge.loss = std::move(loss);
      if (e < static_cast<int>(up.edge_chi2_stale.size())) up.edge_chi2_stale[e] = 1;
      if (k + 1 == top() && top_engine != nullptr) top_recomputed.push_back(e);
      // The level above keeps its coarse factors over this one while it moved little.
      if (k + 1 < top() && !MovedBeyondChangeThreshold(edge.passed_on, edge.factor)) continue;
      edge.passed_on = edge.factor;
    } else {
      e = static_cast<int>(up.edges.size());
      Edge edge;
      edge.factor = std::move(factor);
      edge.cost = std::move(cost);
      edge.loss = std::move(loss);
      edge.absolute = a == b;
      edge.nodes = a == b ? std::vector<int>{a} : std::vector<int>{a, b};
      edge.passed_on = edge.factor;
      up.edges.push_back(std::move(edge));
      ++up.structure;
      up.pair_edge.emplace(std::make_pair(a, b), e);
      up.nodes[a].edges.push_back(e);
      if (b != a) up.nodes[b].edges.push_back(e);
    }
    changed_up.push_back(e);
  }
  return changed_up;
}

Status PoseHierarchy::Impl::ComputePair(int k, int a, int b, int iterations, Factor* factor,
                                        std::unique_ptr<ceres::CostFunction>* cost) {
  Level& low = levels[k];
  const Level& up = levels[k + 1];
  const bool prior = a == b;
  std::vector<int> members = up.nodes[a].members;
  if (!prior) members.insert(members.end(), up.nodes[b].members.begin(), up.nodes[b].members.end());
  std::vector<Pose> poses(members.size());
  internal::LocalProblem problem;
  problem.kind = kind;
  for (size_t i = 0; i < members.size(); ++i) {
    low.nodes[members[i]].local = static_cast<int>(i);
    poses[i] = low.nodes[members[i]].pose;
  }
  for (Pose& p : poses) problem.poses.push_back(p.data());
  ++stamp;
  bool any_absolute = false;
  bool full_absolute = false;
  std::set<int> position_prior_vertices;
  // The factors joining the two groups: when every one carries a robust kernel (loop closures
  // a front-end marked so), the coarse edge carries the first one's, so a wrong closure stays
  // robust one level up (a lone closure between two groups is their coarse edge, mean and
  // information).
  const RobustKernel* cross_kernel = nullptr;
  bool cross_all_robust = true;
  for (int m : members) {
    for (int e : low.nodes[m].edges) {
      Edge& edge = low.edges[e];
      if (edge.stamp == stamp) continue;
      edge.stamp = stamp;
      if (edge.absolute && !prior) continue;
      internal::LocalFactor local;
      for (int n : edge.nodes) {
        if (low.nodes[n].local < 0) break;
        local.variables.push_back(low.nodes[n].local);
      }
      if (local.variables.size() != edge.nodes.size()) continue;
      local.cost = edge.cost.get();
      local.loss = edge.loss.get();
      problem.factors.push_back(local);
      if (!prior && !edge.absolute) {
        bool in_a = false, in_b = false;
        for (int n : edge.nodes) {
          in_a = in_a || low.nodes[n].group == a;
          in_b = in_b || low.nodes[n].group == b;
        }
        if (in_a && in_b) {
          if (edge.loss == nullptr) cross_all_robust = false;
          if (cross_kernel == nullptr && edge.loss != nullptr) cross_kernel = &edge.factor.robust;
        }
      }
      if (edge.absolute) {
        any_absolute = true;
        if (edge.position_only) {
          position_prior_vertices.insert(edge.nodes[0]);
        } else {
          full_absolute = true;
        }
      }
    }
  }
  for (int m : members) low.nodes[m].local = -1;
  const int needed = kind == VertexKind::kSE2 ? 2 : 3;
  if (prior) {
    if (!any_absolute) return Status::FailedPrecondition("no absolute factor in the group");
    if (!full_absolute && static_cast<int>(position_prior_vertices.size()) < needed) {
      return Status::FailedPrecondition("the group's position priors do not pin it");
    }
    const int rep = static_cast<int>(
        std::find(members.begin(), members.end(), up.nodes[a].representative) - members.begin());
    return internal::SolveCoarsePrior(&problem, rep, up.nodes[a].id, iterations, *registry, factor,
                                      cost);
  }
  const int from = static_cast<int>(
      std::find(members.begin(), members.end(), up.nodes[a].representative) - members.begin());
  const int to = static_cast<int>(
      std::find(members.begin(), members.end(), up.nodes[b].representative) - members.begin());
  CAIRN_RETURN_IF_ERROR(internal::SolveCoarseEdge(
      &problem, from, to, up.nodes[a].id, up.nodes[b].id, iterations, *registry, factor, cost));
  if (cross_all_robust && cross_kernel != nullptr) factor->robust = *cross_kernel;
  return Status::Ok();
}

void PoseHierarchy::Impl::RecomputeAll(int iterations, HierarchyStepStats* stats) {
  for (int k = 0; k < top(); ++k) {
    Level& up = levels[k + 1];
    for (Node& node : up.nodes) node.pose = levels[k].nodes[node.representative].pose;
    for (auto& [pair, e] : up.pair_edge) {
      Factor factor;
      std::unique_ptr<ceres::CostFunction> cost;
      if (!ComputePair(k, pair.first, pair.second, iterations, &factor, &cost).ok()) continue;
      up.edges[e].factor = std::move(factor);
      up.edges[e].cost = std::move(cost);
      up.edges[e].loss = MakeLossFunction(up.edges[e].factor.robust);
      up.edges[e].passed_on = up.edges[e].factor;  // the level above is recomputed from it
      ++stats->coarse_edges_recomputed;
    }
  }
  for (Level& level : levels) level.all_chi2_stale = true;
  ResetTopEngine();
  top_chi2 = internal::LocalChi2(LevelProblem(top()));
  ++version;
}

}  // namespace cairn
