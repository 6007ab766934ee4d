#include "cairn/hierarchy/hierarchy.h"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <deque>
#include <map>
#include <numeric>
#include <set>
#include <string>
#include <unordered_map>
#include <utility>

#include <glog/logging.h>

#include "cairn/core/pose.h"
#include "cairn/factors/pose_prior.h"
#include "cairn/factors/relative_pose_se2.h"
#include "cairn/factors/relative_pose_se3.h"
#include "coarse_edge_solver.h"
#include "consistency.h"
#include "local_solver.h"

namespace cairn {
namespace {

using Pose = std::array<double, kMaxVertexAmbientSize>;

struct Node {
  VertexId id = 0;
  Pose pose{};
  bool fixed = false;      // level 0: a FIX'd vertex (Build)
  std::vector<int> edges;  // indices into Level::edges that use this node
  int group = -1;          // index of its coarse node one level up (-1: top level or not yet grouped)
  int depth = 0;           // hops to the group's representative, inside the group
  std::vector<int> members;  // level >= 1: member indices one level down, insertion order
  int representative = -1;   // level >= 1: index one level down
  int local = -1;            // scratch: index in a sub-problem, -1 outside
};

struct Edge {
  Factor factor;
  std::unique_ptr<ceres::CostFunction> cost;
  std::vector<int> nodes;  // indices into Level::nodes, factor.vertices order
  bool absolute = false;
  bool position_only = false;
  int stamp = 0;  // scratch: last sub-problem that collected it
};

struct Level {
  std::vector<Node> nodes;
  std::vector<Edge> edges;
  std::unordered_map<VertexId, int> index;
  std::map<std::pair<int, int>, int> pair_edge;  // coarse levels: (a, b) a < b, or (a, a) prior
  // Bumped whenever a node or an edge is added: the key of the level's Gauss-Newton structure.
  uint64_t structure = 0;
  // Each edge's chi2 at the current estimates, for the top level's "did chi2 rise" test without
  // evaluating every edge each step: entries flagged stale (recomputed edges; edges past the end
  // are new) are re-evaluated, all of them when any of the level's poses changed.
  std::vector<double> edge_chi2;
  std::vector<char> edge_chi2_stale;
  bool all_chi2_stale = true;
  mutable std::unique_ptr<PoseGraph> cache;
  mutable uint64_t cache_version = 0;
};

SE2 ToSE2(const Pose& p) { return SE2::FromArray(p.data()); }
SE3 ToSE3(const Pose& p) { return SE3::FromArray(p.data()); }

// Translation distance (m) and rotation angle (rad) between two poses.
void PoseDifference(VertexKind kind, const Pose& a, const Pose& b, double* translation, double* rotation) {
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

double Seconds(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

}  // namespace

struct PoseHierarchy::Impl {
  Impl(const HierarchyOptions& o, VertexKind k, const FactorRegistry* r)
      : options(o), kind(k), registry(r), graph0(r), levels(o.levels) {}

  HierarchyOptions options;
  VertexKind kind;
  const FactorRegistry* registry;
  // Level 0 as a PoseGraph: validates every insertion exactly as PoseGraph does, and is level(0)
  // (estimates synced from levels[0] when asked for).
  mutable PoseGraph graph0;
  std::vector<Level> levels;
  std::vector<int> pending_nodes;  // level-0 node indices not grouped yet
  std::vector<int> pending_edges;  // level-0 edge indices not yet seen by level 1
  double top_chi2 = 0.0;           // top level's chi2 after the last step
  // The top level's local problem (LevelProblem), kept while the top's structure stays
  // (top_problem_structure == levels[top()].structure), and its solver's sparse structure.
  internal::LocalProblem top_problem;
  uint64_t top_problem_structure = UINT64_MAX;
  internal::GaussNewtonCache top_cache;
  // Online refinement over budget (options.online_refine_max_seeds): per level, the moved nodes
  // not refined yet, oldest first, with a membership flag per node; later steps take them first.
  std::vector<std::deque<int>> refine_backlog;
  std::vector<std::vector<char>> in_backlog;
  uint64_t version = 1;            // bumped on every change, for level() caches
  int stamp = 0;

  int top() const { return static_cast<int>(levels.size()) - 1; }

  Status AddVertex(VertexId id, const double* estimate, bool fixed) {
    CAIRN_RETURN_IF_ERROR(graph0.AddVertex(id, kind, estimate, fixed));
    Level& l0 = levels[0];
    Node node;
    node.id = id;
    node.pose = graph0.FindVertex(id)->estimate;
    node.fixed = fixed;
    l0.index.emplace(id, static_cast<int>(l0.nodes.size()));
    l0.nodes.push_back(std::move(node));
    pending_nodes.push_back(static_cast<int>(l0.nodes.size()) - 1);
    ++l0.structure;
    ++version;
    return Status::Ok();
  }

  Status AddFactor(const Factor& factor) {
    CAIRN_RETURN_IF_ERROR(graph0.AddFactor(factor));
    const FactorType* type = registry->Find(factor.tag);
    Level& l0 = levels[0];
    Edge edge;
    edge.factor = graph0.factors().back();
    edge.cost = type->make_cost(edge.factor);
    if (edge.cost == nullptr) return Status::Internal(factor.tag + ": make_cost returned null");
    edge.absolute = type->is_absolute;
    edge.position_only = type->position_only;
    const int e = static_cast<int>(l0.edges.size());
    for (VertexId id : factor.vertices) {
      const int n = l0.index.at(id);
      edge.nodes.push_back(n);
      l0.nodes[n].edges.push_back(e);
    }
    l0.edges.push_back(std::move(edge));
    pending_edges.push_back(e);
    ++l0.structure;
    ++version;
    return Status::Ok();
  }

  // Groups `new_nodes` of level k (insertion order) into level k+1 and recomputes the coarse edges
  // that `changed_edges` (new or changed level-k edges) and the grown groups affect; recurses up.
  void ProcessLevel(int k, const std::vector<int>& new_nodes, const std::vector<int>& changed_edges,
                    HierarchyStepStats* stats) {
    if (k >= top()) return;
    Level& low = levels[k];
    Level& up = levels[k + 1];
    const int distance = options.GroupDistance(k);
    std::vector<int> new_up_nodes;
    std::set<int> grown;  // up nodes that gained a member (or whose inside changed)
    for (int n : new_nodes) {
      Node& node = low.nodes[n];
      int best = -1;  // neighbour to join through
      for (int e : node.edges) {
        const Edge& edge = low.edges[e];
        if (edge.absolute) continue;
        for (int m : edge.nodes) {
          // Joining through m keeps every member within `distance` hops of the representative.
          if (m == n || low.nodes[m].group < 0 || low.nodes[m].depth >= distance) continue;
          if (best < 0 || low.nodes[m].depth < low.nodes[best].depth ||
              (low.nodes[m].depth == low.nodes[best].depth && low.nodes[m].group < low.nodes[best].group)) {
            best = m;
          }
        }
      }
      if (best >= 0) {
        node.group = low.nodes[best].group;
        node.depth = low.nodes[best].depth + 1;
        up.nodes[node.group].members.push_back(n);
        grown.insert(node.group);
      } else {
        Node coarse;
        coarse.id = node.id;
        coarse.pose = node.pose;
        coarse.members = {n};
        coarse.representative = n;
        node.group = static_cast<int>(up.nodes.size());
        node.depth = 0;
        up.index.emplace(coarse.id, node.group);
        up.nodes.push_back(std::move(coarse));
        ++up.structure;
        new_up_nodes.push_back(node.group);
        ++stats->new_groups;
      }
    }
    std::set<std::pair<int, int>> dirty;
    for (int e : changed_edges) {
      const Edge& edge = low.edges[e];
      std::vector<int> groups;
      for (int m : edge.nodes) groups.push_back(low.nodes[m].group);
      std::sort(groups.begin(), groups.end());
      groups.erase(std::unique(groups.begin(), groups.end()), groups.end());
      if (edge.absolute) {
        dirty.emplace(groups[0], groups[0]);
        grown.insert(groups[0]);
      } else if (groups.size() == 1) {
        grown.insert(groups[0]);
      } else {
        for (size_t i = 0; i < groups.size(); ++i) {
          for (size_t j = i + 1; j < groups.size(); ++j) dirty.emplace(groups[i], groups[j]);
        }
      }
    }
    for (int g : grown) {
      for (int e : up.nodes[g].edges) {
        const std::vector<int>& ends = up.edges[e].nodes;
        dirty.emplace(ends.front(), ends.back());
      }
    }
    std::vector<int> changed_up;
    for (const auto& [a, b] : dirty) {
      Factor factor;
      std::unique_ptr<ceres::CostFunction> cost;
      const Status status = ComputePair(k, a, b, options.coarse_edge_iterations, &factor, &cost);
      if (!status.ok()) {
        VLOG(1) << "level " << k + 1 << ": no coarse factor " << up.nodes[a].id << "-" << up.nodes[b].id
                << ": " << status.message();
        continue;
      }
      ++stats->coarse_edges_recomputed;
      auto it = up.pair_edge.find({a, b});
      int e;
      if (it != up.pair_edge.end()) {
        e = it->second;
        up.edges[e].factor = std::move(factor);
        up.edges[e].cost = std::move(cost);
        if (e < static_cast<int>(up.edge_chi2_stale.size())) up.edge_chi2_stale[e] = 1;
      } else {
        e = static_cast<int>(up.edges.size());
        Edge edge;
        edge.factor = std::move(factor);
        edge.cost = std::move(cost);
        edge.absolute = a == b;
        edge.nodes = a == b ? std::vector<int>{a} : std::vector<int>{a, b};
        up.edges.push_back(std::move(edge));
        ++up.structure;
        up.pair_edge.emplace(std::make_pair(a, b), e);
        up.nodes[a].edges.push_back(e);
        if (b != a) up.nodes[b].edges.push_back(e);
      }
      changed_up.push_back(e);
    }
    ProcessLevel(k + 1, new_up_nodes, changed_up, stats);
  }

  // The coarse edge (a != b) or coarse prior (a == b) between level-(k+1) nodes a and b, from
  // their members at level k, after `iterations` Gauss-Newton steps on their union (0: linearized
  // at the level-k estimates, the mean their relative pose).
  Status ComputePair(int k, int a, int b, int iterations, Factor* factor,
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
        problem.factors.push_back(local);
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
      const int rep = static_cast<int>(std::find(members.begin(), members.end(), up.nodes[a].representative) -
                                       members.begin());
      return internal::SolveCoarsePrior(&problem, rep, up.nodes[a].id, iterations, *registry, factor, cost);
    }
    const int from = static_cast<int>(std::find(members.begin(), members.end(), up.nodes[a].representative) -
                                      members.begin());
    const int to = static_cast<int>(std::find(members.begin(), members.end(), up.nodes[b].representative) -
                                    members.begin());
    return internal::SolveCoarseEdge(&problem, from, to, up.nodes[a].id, up.nodes[b].id, iterations, *registry,
                                     factor, cost);
  }

  // Applies the queued level-0 insertions up the levels.
  void ProcessPending(HierarchyStepStats* stats) {
    stats->new_vertices += static_cast<int>(pending_nodes.size());
    if (top() == 0) {
      for (int n : pending_nodes) levels[0].nodes[n].group = -1;
    }
    std::vector<int> nodes;
    std::vector<int> edges;
    nodes.swap(pending_nodes);
    edges.swap(pending_edges);
    ProcessLevel(0, nodes, edges, stats);
    ++version;
  }

  // The local problem of a whole level (poses in place), with cairn's gauge per component: held
  // are FIX'd nodes; a component with neither a FIX'd node nor an anchoring absolute factor (a
  // full one, or position-only ones on >= 2 (SE2) / 3 (SE3) vertices) holds its lowest-id node.
  internal::LocalProblem LevelProblem(int k) {
    Level& level = levels[k];
    const int n = static_cast<int>(level.nodes.size());
    std::vector<int> parent(n);
    std::iota(parent.begin(), parent.end(), 0);
    auto find = [&](int x) {
      while (parent[x] != x) x = parent[x] = parent[parent[x]];
      return x;
    };
    internal::LocalProblem problem;
    problem.kind = kind;
    problem.held.assign(n, 0);
    for (Node& node : level.nodes) problem.poses.push_back(node.pose.data());
    for (const Edge& edge : level.edges) {
      internal::LocalFactor local;
      local.cost = edge.cost.get();
      local.variables = edge.nodes;
      problem.factors.push_back(local);
      for (size_t i = 1; i < edge.nodes.size(); ++i) parent[find(edge.nodes[i])] = find(edge.nodes[0]);
    }
    std::vector<char> anchored(n, 0);
    std::vector<std::set<int>> position_vertices(n);
    for (const Edge& edge : level.edges) {
      if (!edge.absolute) continue;
      const int root = find(edge.nodes[0]);
      if (edge.position_only) {
        position_vertices[root].insert(edge.nodes[0]);
      } else {
        anchored[root] = 1;
      }
    }
    const size_t needed = kind == VertexKind::kSE2 ? 2 : 3;
    std::vector<int> gauge(n, -1);
    for (int i = 0; i < n; ++i) {
      const int root = find(i);
      if (level.nodes[i].fixed) {
        problem.held[i] = 1;
        anchored[root] = 1;
      }
      if (position_vertices[root].size() >= needed) anchored[root] = 1;
    }
    for (int i = 0; i < n; ++i) {
      const int root = find(i);
      if (anchored[root]) continue;
      if (gauge[root] < 0 || level.nodes[i].id < level.nodes[gauge[root]].id) gauge[root] = i;
    }
    for (int i = 0; i < n; ++i) {
      if (gauge[i] >= 0) problem.held[gauge[i]] = 1;
    }
    return problem;
  }

  // The top level's local problem: rebuilt (LevelProblem) when the top's structure changed,
  // else only its cost functions refreshed (recomputed coarse edges get new ones).
  const internal::LocalProblem& TopProblem() {
    Level& level = levels[top()];
    if (top_problem_structure != level.structure) {
      top_problem = LevelProblem(top());
      top_problem_structure = level.structure;
    } else {
      for (size_t e = 0; e < level.edges.size(); ++e) top_problem.factors[e].cost = level.edges[e].cost.get();
    }
    return top_problem;
  }

  // The top level's chi2, re-evaluating only the stale edges (Level::edge_chi2).
  double TopChi2(const internal::LocalProblem& problem) {
    Level& level = levels[top()];
    const size_t edges = level.edges.size();
    if (level.all_chi2_stale) {
      level.edge_chi2_stale.assign(edges, 1);
      level.all_chi2_stale = false;
    }
    level.edge_chi2.resize(edges, 0.0);
    level.edge_chi2_stale.resize(edges, 1);
    double chi2 = 0.0;
    for (size_t e = 0; e < edges; ++e) {
      if (level.edge_chi2_stale[e]) {
        level.edge_chi2[e] = internal::LocalFactorChi2(problem, static_cast<int>(e));
        level.edge_chi2_stale[e] = 0;
      }
      chi2 += level.edge_chi2[e];
    }
    return chi2;
  }

  // Optimizes the top level when its chi2 rose since the last step (or always, `force`); the run
  // stops at `iterations` or an iteration's relative chi2 decrease below `tolerance`.
  Status OptimizeTop(int iterations, double tolerance, bool force, HierarchyStepStats* stats) {
    const internal::LocalProblem& problem = TopProblem();
    const double chi2 = TopChi2(problem);
    const bool rose = chi2 > top_chi2 * (1.0 + 1e-9) + 1e-12;
    top_chi2 = chi2;
    if (!(force || rose) || iterations == 0) {
      stats->top_level_chi2 = chi2;
      return Status::Ok();
    }
    Level& level = levels[top()];
    internal::GaussNewtonResult result;
    const Status status = internal::GaussNewton(problem, iterations, tolerance, &result,
                                                &top_cache, level.structure, &level.edge_chi2);
    if (!status.ok()) {
      level.all_chi2_stale = true;
      return status.WithPrefix("top level");
    }
    level.edge_chi2_stale.assign(level.edges.size(), 0);
    stats->top_level_optimized = true;
    stats->top_level_iterations += result.iterations;
    top_chi2 = result.final_chi2;
    stats->top_level_chi2 = top_chi2;
    ++version;
    return Status::Ok();
  }

  // Moves group g of level k (k >= 1) rigidly so its representative (level k-1) sits on g's pose.
  void MoveGroup(int k, int g, std::vector<int>* moved, HierarchyStepStats* stats) {
    Level& up = levels[k];
    Level& low = levels[k - 1];
    const Node& coarse = up.nodes[g];
    const Pose& rep = low.nodes[coarse.representative].pose;
    if (kind == VertexKind::kSE2) {
      const SE2 correction = ToSE2(coarse.pose) * ToSE2(rep).Inverse();
      for (int m : coarse.members) (correction * ToSE2(low.nodes[m].pose)).ToArray(low.nodes[m].pose.data());
    } else {
      const SE3 correction = ToSE3(coarse.pose) * ToSE3(rep).Inverse();
      for (int m : coarse.members) (correction * ToSE3(low.nodes[m].pose)).ToArray(low.nodes[m].pose.data());
    }
    low.all_chi2_stale = true;
    ++stats->groups_moved;
    if (k == 1) stats->level0_vertices_moved += static_cast<int>(coarse.members.size());
    moved->insert(moved->end(), coarse.members.begin(), coarse.members.end());
  }

  // The coarse node one level up that `n` (level k) represents, or -1.
  int RepresentedBy(int k, int n) const {
    if (k >= top()) return -1;
    const int g = levels[k].nodes[n].group;
    return g >= 0 && levels[k + 1].nodes[g].representative == n ? g : -1;
  }

  // Optimizes the level-k region within `radius` hops of `seeds`: the nodes one hop further
  // (the boundary) are held, and so are the region's representatives, at their coarse node's
  // pose one level up (the coarse estimate as constraint). `*changed` lists the free nodes.
  Status RefineRegion(int k, const std::vector<int>& seeds, int radius, int iterations,
                      std::vector<int>* changed, HierarchyStepStats* stats) {
    changed->clear();
    Level& level = levels[k];
    std::vector<int> region;
    std::vector<int> hops;
    for (int n : seeds) {
      if (level.nodes[n].local >= 0) continue;
      level.nodes[n].local = static_cast<int>(region.size());
      region.push_back(n);
      hops.push_back(0);
    }
    for (size_t i = 0; i < region.size(); ++i) {
      if (hops[i] > radius) continue;
      for (int e : level.nodes[region[i]].edges) {
        for (int m : level.edges[e].nodes) {
          if (level.nodes[m].local >= 0) continue;
          level.nodes[m].local = static_cast<int>(region.size());
          region.push_back(m);
          hops.push_back(hops[i] + 1);
        }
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
        for (int m : edge.nodes) local.variables.push_back(level.nodes[m].local);
        if (std::find(local.variables.begin(), local.variables.end(), -1) != local.variables.end()) continue;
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

  // Appends `moved` (level-k nodes) to level k's backlog and moves up to the per-step budget of
  // backlog nodes (oldest first) into `*seeds`, so one big correction is refined over a few steps
  // instead of all in one.
  void QueueAndTakeSeeds(int k, const std::vector<int>& moved, int budget, std::vector<int>* seeds) {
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

  // Item 4, top-down: a coarse node that differs from its representative by more than the
  // thresholds moves its group rigidly. With `refine`, the moved groups and the ancestors of
  // `new_nodes` (level-0 indices) are then refined on each level (RefineRegion, radius
  // online_refine_radius; at most `seed_budget` moved nodes per level, 0: all, the rest wait in
  // the backlog), so corrections reach the groups' insides and the new node's region
  // as HOG-Man's local re-optimization does; only the nodes so changed are compared one level
  // further down.
  void Propagate(const std::vector<int>& new_nodes, bool refine, int seed_budget, HierarchyStepStats* stats) {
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
        PoseDifference(kind, coarse.pose, levels[k - 1].nodes[coarse.representative].pose, &translation, &rotation);
        if (translation > options.propagation_translation || rotation > options.propagation_rotation) {
          MoveGroup(k, g, &moved, stats);
        }
      }
      if (refine && options.online_refine_iterations > 0) {
        // Level 0 refines only the new vertices' region (its moved groups keep their shape: a
        // group is a few poses); coarse levels refine their moved groups too.
        std::vector<int> seeds = new_at[k - 1];
        if (k - 1 >= options.refine_moved_from_level) QueueAndTakeSeeds(k - 1, moved, seed_budget, &seeds);
        std::vector<int> changed;
        if (!seeds.empty()) {
          const Status status = RefineRegion(k - 1, seeds, options.online_refine_radius,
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

  // One more Build round: coarse factors recomputed from the unions of the current (refined)
  // level 0, the top level optimized, and every level below refined as a whole against its
  // parents (representatives held at their coarse poses), top down. A level whose refinement
  // fails (singular) keeps its estimate, as in Propagate.
  Status BuildRound(HierarchyStepStats* stats) {
    RecomputeAll(options.coarse_edge_iterations, stats);
    CAIRN_RETURN_IF_ERROR(
        OptimizeTop(options.build_top_level_iterations, options.relative_chi2_tolerance, /*force=*/true, stats));
    for (int k = top() - 1; k >= 0; --k) {
      std::vector<int> all(levels[k].nodes.size());
      std::iota(all.begin(), all.end(), 0);
      std::vector<int> changed;
      const Status status = RefineRegion(k, all, /*radius=*/0, options.build_top_level_iterations, &changed, stats);
      if (!status.ok()) VLOG(1) << "Build: level " << k << " refinement: " << status.message();
    }
    return Status::Ok();
  }

  // Puts every coarse node on its representative and recomputes every coarse factor, bottom up,
  // with `iterations` Gauss-Newton steps per union (see ComputePair).
  void RecomputeAll(int iterations, HierarchyStepStats* stats) {
    for (int k = 0; k < top(); ++k) {
      Level& up = levels[k + 1];
      for (Node& node : up.nodes) node.pose = levels[k].nodes[node.representative].pose;
      for (auto& [pair, e] : up.pair_edge) {
        Factor factor;
        std::unique_ptr<ceres::CostFunction> cost;
        if (!ComputePair(k, pair.first, pair.second, iterations, &factor, &cost).ok()) continue;
        up.edges[e].factor = std::move(factor);
        up.edges[e].cost = std::move(cost);
        ++stats->coarse_edges_recomputed;
      }
    }
    for (Level& level : levels) level.all_chi2_stale = true;
    top_chi2 = internal::LocalChi2(LevelProblem(top()));
    ++version;
  }

  void SyncGraph0() const {
    for (const Node& node : levels[0].nodes) {
      const Vertex* vertex = graph0.FindVertex(node.id);
      if (!std::equal(node.pose.begin(), node.pose.begin() + AmbientSize(kind), vertex->estimate.begin())) {
        CHECK(graph0.SetEstimate(node.id, node.pose.data()).ok());
      }
    }
  }

  const PoseGraph& LevelGraph(int k) const {
    if (k == 0) {
      SyncGraph0();
      return graph0;
    }
    const Level& level = levels[k];
    if (level.cache != nullptr && level.cache_version == version) return *level.cache;
    auto graph = std::make_unique<PoseGraph>(registry);
    for (const Node& node : level.nodes) {
      const Status status = graph->AddVertex(node.id, kind, node.pose.data());
      LOG_IF(WARNING, !status.ok()) << "level " << k << ": node left out: " << status.ToString();
    }
    for (const Edge& edge : level.edges) {
      // Coarse factors are validated when made (coarse_edge_solver.cc); never abort on one here.
      const Status status = graph->AddFactor(edge.factor);
      LOG_IF(WARNING, !status.ok()) << "level " << k << ": coarse factor left out: " << status.ToString();
    }
    level.cache = std::move(graph);
    level.cache_version = version;
    return *level.cache;
  }
};

Status PoseHierarchy::Create(const HierarchyOptions& options, VertexKind kind, const FactorRegistry* registry,
                             std::unique_ptr<PoseHierarchy>* out) {
  CAIRN_RETURN_IF_ERROR(options.Validate());
  if (registry == nullptr) return Status::InvalidArgument("PoseHierarchy needs a factor registry");
  const bool planar = kind == VertexKind::kSE2;
  for (const char* tag : {planar ? kRelativePoseSE2Tag : kRelativePoseSE3Tag,
                          planar ? kPosePriorSE2Tag : kPosePriorSE3Tag}) {
    if (registry->Find(tag) == nullptr) {
      return Status::InvalidArgument(std::string("the registry has no ") + tag +
                                     " (coarse levels need the built-in factors: RegisterBuiltinFactors)");
    }
  }
  out->reset(new PoseHierarchy(std::make_unique<Impl>(options, kind, registry)));
  return Status::Ok();
}

PoseHierarchy::PoseHierarchy(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
PoseHierarchy::~PoseHierarchy() = default;

Status PoseHierarchy::AddVertex(VertexId id, const double* estimate) {
  if (estimate == nullptr) return Status::InvalidArgument("vertex " + std::to_string(id) + ": no estimate");
  return impl_->AddVertex(id, estimate, /*fixed=*/false);
}

Status PoseHierarchy::AddFactor(const Factor& factor) { return impl_->AddFactor(factor); }

Status PoseHierarchy::Update(HierarchyStepStats* stats) {
  const auto start = std::chrono::steady_clock::now();
  HierarchyStepStats local;
  const std::vector<int> new_nodes = impl_->pending_nodes;
  impl_->ProcessPending(&local);
  local.grouping_seconds = Seconds(start);
  const auto top_start = std::chrono::steady_clock::now();
  CAIRN_RETURN_IF_ERROR(impl_->OptimizeTop(impl_->options.top_level_iterations,
                                           impl_->options.online_top_level_tolerance, /*force=*/false, &local));
  local.top_level_seconds = Seconds(top_start);
  const auto propagation_start = std::chrono::steady_clock::now();
  impl_->Propagate(new_nodes, /*refine=*/true, impl_->options.online_refine_max_seeds, &local);
  local.propagation_seconds = Seconds(propagation_start);
  local.seconds = Seconds(start);
  if (stats != nullptr) *stats = local;
  return Status::Ok();
}

Status PoseHierarchy::Build(const PoseGraph& graph, HierarchyStepStats* stats) {
  const auto start = std::chrono::steady_clock::now();
  if (!impl_->levels[0].nodes.empty()) return Status::FailedPrecondition("Build needs an empty hierarchy");
  if (&graph.registry() != impl_->registry) {
    // Tags are looked up in the hierarchy's registry; a different registry may still know them.
    VLOG(1) << "Build: the graph's registry differs from the hierarchy's";
  }
  std::vector<int> order(graph.vertices().size());
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(),
            [&](int a, int b) { return graph.vertices()[a].id < graph.vertices()[b].id; });
  std::vector<int> position(graph.vertices().size());
  for (size_t i = 0; i < order.size(); ++i) position[order[i]] = static_cast<int>(i);
  std::vector<std::vector<int>> factors_at(order.size());
  for (size_t f = 0; f < graph.factors().size(); ++f) {
    int last = 0;
    for (VertexId id : graph.factors()[f].vertices) last = std::max(last, position[graph.VertexIndex(id)]);
    factors_at[last].push_back(static_cast<int>(f));
  }
  for (size_t i = 0; i < order.size(); ++i) {
    const Vertex& vertex = graph.vertices()[order[i]];
    if (!IsPoseOfKind(vertex, impl_->kind)) {
      return Status::InvalidArgument("vertex " + std::to_string(vertex.id) + " is " + graph.VariableTypeOf(vertex).name +
                                     ", the hierarchy is " + VertexKindName(impl_->kind));
    }
    CAIRN_RETURN_IF_ERROR(impl_->AddVertex(vertex.id, vertex.estimate.data(), vertex.fixed));
    for (int f : factors_at[i]) CAIRN_RETURN_IF_ERROR(impl_->AddFactor(graph.factors()[f]));
  }
  HierarchyStepStats local;
  impl_->ProcessPending(&local);
  CAIRN_RETURN_IF_ERROR(impl_->OptimizeTop(impl_->options.build_top_level_iterations,
                                           impl_->options.relative_chi2_tolerance, /*force=*/true, &local));
  // Top-down sweep: every level refined against its parents (all nodes are new), so level 0
  // without a final pass follows the coarse solution beyond rigid group moves.
  std::vector<int> all(impl_->levels[0].nodes.size());
  std::iota(all.begin(), all.end(), 0);
  impl_->Propagate(all, /*refine=*/true, /*seed_budget=*/0, &local);
  for (int round = 1; round < impl_->options.build_rounds; ++round) {
    CAIRN_RETURN_IF_ERROR(impl_->BuildRound(&local));
  }
  local.seconds = Seconds(start);
  if (stats != nullptr) *stats = local;
  return Status::Ok();
}

Status PoseHierarchy::PropagateCorrections(HierarchyStepStats* stats) {
  const auto start = std::chrono::steady_clock::now();
  HierarchyStepStats local;
  impl_->Propagate({}, /*refine=*/false, /*seed_budget=*/0, &local);
  local.seconds = Seconds(start);
  if (stats != nullptr) *stats = local;
  return Status::Ok();
}

Status PoseHierarchy::RefineAround(VertexId id, int radius, HierarchyStepStats* stats) {
  const auto start = std::chrono::steady_clock::now();
  Impl& impl = *impl_;
  if (!impl.pending_nodes.empty() || !impl.pending_edges.empty()) {
    return Status::FailedPrecondition("RefineAround: call Update first (insertions are queued)");
  }
  auto it = impl.levels[0].index.find(id);
  if (it == impl.levels[0].index.end()) {
    return Status::NotFound("vertex " + std::to_string(id) + " is not in the hierarchy");
  }
  if (radius < 0) radius = impl.options.refine_radius;
  HierarchyStepStats local;
  std::vector<int> changed;
  CAIRN_RETURN_IF_ERROR(impl.RefineRegion(0, {it->second}, radius, impl.options.refine_iterations,
                                          &changed, &local)
                            .WithPrefix("RefineAround " + std::to_string(id)));
  local.seconds = Seconds(start);
  if (stats != nullptr) *stats = local;
  return Status::Ok();
}

Status PoseHierarchy::OptimizeLevel0(const OptimizerOptions& options, OptimizerSummary* summary) {
  Impl& impl = *impl_;
  if (!impl.pending_nodes.empty() || !impl.pending_edges.empty()) {
    return Status::FailedPrecondition("OptimizeLevel0: call Update first (insertions are queued)");
  }
  impl.SyncGraph0();
  if (impl.graph0.factors().empty()) {  // nothing to optimize (e.g. a single vertex)
    CAIRN_RETURN_IF_ERROR(options.Validate());
    if (summary != nullptr) *summary = OptimizerSummary();
    return Status::Ok();
  }
  OptimizerSummary local_summary;
  CAIRN_RETURN_IF_ERROR(Optimize(&impl.graph0, options, summary != nullptr ? summary : &local_summary));
  for (Node& node : impl.levels[0].nodes) node.pose = impl.graph0.FindVertex(node.id)->estimate;
  HierarchyStepStats stats;
  impl.RecomputeAll(impl.options.final_pass_summarizes_optimum ? 0 : impl.options.coarse_edge_iterations, &stats);
  return Status::Ok();
}

Status PoseHierarchy::SetNodePose(int level, VertexId id, const double* estimate) {
  if (level < 0 || level >= num_levels()) return Status::InvalidArgument("no level " + std::to_string(level));
  Level& l = impl_->levels[level];
  auto it = l.index.find(id);
  if (it == l.index.end()) {
    return Status::NotFound("no node " + std::to_string(id) + " at level " + std::to_string(level));
  }
  const int a = AmbientSize(impl_->kind);
  Pose pose{};
  std::copy(estimate, estimate + a, pose.begin());
  for (int i = 0; i < a; ++i) {
    if (!std::isfinite(pose[i])) return Status::InvalidArgument("non-finite estimate");
  }
  if (impl_->kind == VertexKind::kSE3) {
    const double norm = Eigen::Map<const Eigen::Vector4d>(pose.data() + 3).norm();
    if (norm < 1e-12) return Status::InvalidArgument("zero quaternion");
    for (int i = 3; i < 7; ++i) pose[i] /= norm;
  } else {
    pose[2] = WrapAngle(pose[2]);
  }
  l.nodes[it->second].pose = pose;
  l.all_chi2_stale = true;
  ++impl_->version;
  return Status::Ok();
}

VertexKind PoseHierarchy::kind() const { return impl_->kind; }
const HierarchyOptions& PoseHierarchy::options() const { return impl_->options; }
int PoseHierarchy::num_levels() const { return static_cast<int>(impl_->levels.size()); }

const PoseGraph& PoseHierarchy::level(int k) const {
  CHECK(k >= 0 && k < num_levels()) << "no level " << k;
  return impl_->LevelGraph(k);
}

int PoseHierarchy::num_nodes(int k) const {
  if (k < 0 || k >= num_levels()) return 0;
  return static_cast<int>(impl_->levels[k].nodes.size());
}

const double* PoseHierarchy::NodeEstimate(int k, VertexId id) const {
  if (k < 0 || k >= num_levels()) return nullptr;
  const Level& l = impl_->levels[k];
  auto it = l.index.find(id);
  return it == l.index.end() ? nullptr : l.nodes[it->second].pose.data();
}

std::vector<GroupMembership> PoseHierarchy::Groups(int k) const {
  std::vector<GroupMembership> out;
  if (k < 0 || k + 1 >= num_levels()) return out;
  const Level& low = impl_->levels[k];
  const Level& up = impl_->levels[k + 1];
  for (const Node& node : low.nodes) {
    if (node.group < 0) continue;
    out.push_back({node.id, up.nodes[node.group].id, node.depth});
  }
  return out;
}

std::vector<VertexId> PoseHierarchy::GroupMembers(int k, VertexId group) const {
  std::vector<VertexId> out;
  if (k < 0 || k + 1 >= num_levels()) return out;
  const Level& up = impl_->levels[k + 1];
  auto it = up.index.find(group);
  if (it == up.index.end()) return out;
  for (int m : up.nodes[it->second].members) out.push_back(impl_->levels[k].nodes[m].id);
  return out;
}

bool PoseHierarchy::AncestorAt(VertexId id, int level, VertexId* ancestor) const {
  if (level < 0 || level >= num_levels()) return false;
  auto it = impl_->levels[0].index.find(id);
  if (it == impl_->levels[0].index.end()) return false;
  int n = it->second;
  for (int k = 0; k < level; ++k) {
    n = impl_->levels[k].nodes[n].group;
    if (n < 0) return false;
  }
  *ancestor = impl_->levels[level].nodes[n].id;
  return true;
}

Status PoseHierarchy::ComputeLevelCovariances(int k, const std::vector<VertexId>& ids,
                                              std::vector<VertexCovariance>* out) const {
  if (k < 0 || k >= num_levels()) return Status::InvalidArgument("no level " + std::to_string(k));
  return ComputeMarginalCovariances(level(k), ids, out);
}

Status PoseHierarchy::ComputeConsistencyReport(int level_index, const OptimizerOptions& full_options,
                                               ConsistencyReport* report) const {
  if (level_index < 1 || level_index >= num_levels()) {
    return Status::InvalidArgument("the consistency report needs a coarse level in [1, " +
                                   std::to_string(num_levels() - 1) + "], got " + std::to_string(level_index));
  }
  return internal::CompareWithFullProblem(level(0), level(level_index), level_index, impl_->options,
                                          full_options, report);
}

}  // namespace cairn
