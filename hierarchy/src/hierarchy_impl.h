#ifndef CAIRN_HIERARCHY_SRC_HIERARCHY_IMPL_H_
#define CAIRN_HIERARCHY_SRC_HIERARCHY_IMPL_H_

#include <array>
#include <cstdint>
#include <deque>
#include <map>
#include <memory>
#include <set>
#include <unordered_map>
#include <utility>
#include <vector>

#include <ceres/cost_function.h>
#include <ceres/loss_function.h>

#include "cairn/core/factor.h"
#include "cairn/core/factor_registry.h"
#include "cairn/core/pose_graph.h"
#include "cairn/core/status.h"
#include "cairn/core/vertex.h"
#include "cairn/hierarchy/hierarchy.h"
#include "cairn/hierarchy/hierarchy_options.h"
#include "cairn/solvers/incremental_optimizer.h"
#include "local_solver.h"

namespace cairn {
namespace internal {

// A node's estimate: AmbientSize values of the hierarchy's vertex kind.
using LevelPose = std::array<double, kMaxVertexAmbientSize>;

// A node of one level: a level-0 vertex, or (level >= 1) a group of nodes one level down.
struct LevelNode {
  VertexId id = 0;
  LevelPose pose{};
  bool fixed = false;      // level 0: a FIX'd vertex (Build)
  std::vector<int> edges;  // indices into Level::edges that use this node
  // Index of its coarse node one level up (-1: top level or not yet grouped).
  int group = -1;
  int depth = 0;             // hops to the group's representative, inside the group
  std::vector<int> members;  // level >= 1: member indices one level down, insertion order
  int representative = -1;   // level >= 1: index one level down
  int local = -1;            // scratch: index in a sub-problem, -1 outside
};

// A factor of one level: an inserted level-0 factor, or a coarse edge / coarse prior.
struct LevelEdge {
  Factor factor;
  std::unique_ptr<ceres::CostFunction> cost;
  std::unique_ptr<ceres::LossFunction> loss;  // factor.robust's kernel (null: none)
  std::vector<int> nodes;                     // indices into Level::nodes, factor.vertices order
  bool absolute = false;
  bool position_only = false;
  int stamp = 0;  // scratch: last sub-problem that collected it
  // Coarse levels: the version of `factor` last passed on to the level above (which then
  // recomputed its coarse factors over it), see HierarchyOptions::coarse_factor_change.
  Factor passed_on;
};

struct Level {
  std::vector<LevelNode> nodes;
  std::vector<LevelEdge> edges;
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

}  // namespace internal

// The hierarchy's state and its parts, one file each: level-0 insertion
// (hierarchy_insertion.cc), grouping (hierarchy_grouping.cc), coarse edges
// (hierarchy_coarse_edges.cc), the level problems and the top level's optimization
// (hierarchy_level_problem.cc), top-down propagation (hierarchy_propagation.cc), refinement
// (hierarchy_refinement.cc); the level graphs and PoseHierarchy's public methods are in
// hierarchy.cc.
struct PoseHierarchy::Impl {
  using Pose = internal::LevelPose;
  using Node = internal::LevelNode;
  using Edge = internal::LevelEdge;
  using Level = internal::Level;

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
  // The online top level with HierarchyOptions::incremental_top_level: the exact incremental
  // optimizer over levels[top()], told each step only what changed (new nodes, new coarse
  // factors, recomputed ones that moved beyond options.coarse_factor_change). Null until an Update
  // needs it and after any change of the top's poses it does not make itself (Build, RecomputeAll,
  // SetNodePose), when the next Update builds it again from the level.
  std::unique_ptr<IncrementalOptimizer> top_engine;
  std::vector<int64_t> top_engine_keys;  // per top edge: its factor's key there, -1 none
  std::vector<Factor> top_engine_factors;  // per top edge: the factor the engine holds
  int top_engine_nodes = 0;              // top nodes [0, this) are in the engine
  std::vector<int> top_recomputed;       // top edges recomputed since the engine saw them
  bool top_engine_settled = true;        // its last Update converged
  // Online refinement over budget (options.online_refine_max_seeds): per level, the moved nodes
  // not refined yet, oldest first, with a membership flag per node; later steps take them first.
  std::vector<std::deque<int>> refine_backlog;
  std::vector<std::vector<char>> in_backlog;
  uint64_t version = 1;  // bumped on every change, for level() caches
  int stamp = 0;

  int top() const { return static_cast<int>(levels.size()) - 1; }

  // ---- Level-0 insertion (hierarchy_insertion.cc). Each queues the change for ProcessPending.
  Status AddVertex(VertexId id, const double* estimate, bool fixed);
  Status AddFactor(const Factor& factor);
  // Build's insertion: every vertex of `graph` in ascending id, each followed by its factors to
  // earlier vertices. Fails on a vertex of another kind than the hierarchy's.
  Status InsertGraph(const PoseGraph& graph);

  // ---- Grouping (hierarchy_grouping.cc).
  // Applies the queued level-0 insertions up the levels.
  void ProcessPending(HierarchyStepStats* stats);
  // Groups `new_nodes` of level k (insertion order) into level k+1 and recomputes the coarse edges
  // that `changed_edges` (new or changed level-k edges) and the grown groups affect; recurses up.
  void ProcessLevel(int k, const std::vector<int>& new_nodes, const std::vector<int>& changed_edges,
                    HierarchyStepStats* stats);
  // Puts each of `new_nodes` (level k) into a neighbour's group one level up, or founds a group
  // with it as representative. Returns the founded level-(k+1) nodes; `*leaf_edges` receives the
  // edge by which a new member joined its group when it is its only edge into the group (a leaf
  // changes none of the group's coarse factors).
  std::vector<int> GroupNewNodes(int k, const std::vector<int>& new_nodes,
                                 std::set<int>* leaf_edges, HierarchyStepStats* stats);
  // The level-(k+1) pairs (a, b), a < b, and priors (a, a) whose coarse factor `changed_edges`
  // (level k, every new edge among them) make stale: an edge across groups its pair; an absolute
  // or internal edge, but for `leaf_edges`, changes its group's inside, so every coarse factor of
  // the group.
  std::set<std::pair<int, int>> StalePairs(int k, const std::vector<int>& changed_edges,
                                           const std::set<int>& leaf_edges) const;

  // ---- Coarse edges (hierarchy_coarse_edges.cc).
  // Whether coarse factor `now` differs from `before` by more than
  // options.coarse_factor_change (always with 0, or when they cannot be compared).
  bool MovedBeyondChangeThreshold(const Factor& before, const Factor& now) const;
  // Recomputes the level-(k+1) coarse factors of `pairs` (see StalePairs), adding the new ones to
  // level k+1. Returns the level-(k+1) edges so made and those that moved beyond
  // options.coarse_factor_change from the version last passed on (the level above's stale ones).
  std::vector<int> RecomputePairs(int k, const std::set<std::pair<int, int>>& pairs,
                                  HierarchyStepStats* stats);
  // The coarse edge (a != b) or coarse prior (a == b) between level-(k+1) nodes a and b, from
  // their members at level k, after `iterations` Gauss-Newton steps on their union (0: linearized
  // at the level-k estimates, the mean their relative pose).
  Status ComputePair(int k, int a, int b, int iterations, Factor* factor,
                     std::unique_ptr<ceres::CostFunction>* cost);
  // Puts every coarse node on its representative and recomputes every coarse factor, bottom up,
  // with `iterations` Gauss-Newton steps per union (see ComputePair).
  void RecomputeAll(int iterations, HierarchyStepStats* stats);

  // ---- Level problems and the top level (hierarchy_level_problem.cc).
  // The local problem of a whole level (poses in place), with cairn's gauge per component: held
  // are FIX'd nodes; a component with neither a FIX'd node nor an anchoring absolute factor (a
  // full one, or position-only ones on >= 2 (SE2) / 3 (SE3) vertices) holds its lowest-id node.
  internal::LocalProblem LevelProblem(int k);
  // The top level's local problem: rebuilt (LevelProblem) when the top's structure changed,
  // else only its cost and loss functions refreshed (recomputed coarse edges get new ones).
  const internal::LocalProblem& TopProblem();
  // The top level's chi2, re-evaluating only the stale edges (Level::edge_chi2).
  double TopChi2(const internal::LocalProblem& problem);
  // Optimizes the top level when its chi2 rose since the last step (or always, `force`); the run
  // stops at `iterations` or an iteration's relative chi2 decrease below `tolerance`.
  Status OptimizeTop(int iterations, double tolerance, bool force, HierarchyStepStats* stats);
  // Online, with incremental_top_level: hands the top level's changes since the last call to
  // top_engine (building it first when null), updates it (at most `iterations` Gauss-Newton
  // iterations; 0: nothing is optimized) and copies its estimates into the top nodes.
  Status UpdateTopIncrementally(int iterations, HierarchyStepStats* stats);
  // Hands the top level's new nodes and new or once refused coarse factors, and the recomputed
  // ones that moved beyond options.coarse_factor_change from the engine's copy, to top_engine
  // (created when null); `*changed`: it took any.
  Status SyncTopEngine(bool* changed);
  // Drops top_engine: the top's poses changed outside it.
  void ResetTopEngine();

  // ---- Top-down propagation (hierarchy_propagation.cc).
  // Moves group g of level k (k >= 1) rigidly so its representative (level k-1) sits on g's pose.
  void MoveGroup(int k, int g, std::vector<int>* moved, HierarchyStepStats* stats);
  // Appends `moved` (level-k nodes) to level k's backlog and moves up to the per-step budget of
  // backlog nodes (oldest first) into `*seeds`, so one big correction is refined over a few steps
  // instead of all in one.
  void QueueAndTakeSeeds(int k, const std::vector<int>& moved, int budget, std::vector<int>* seeds);
  // Item 4, top-down: a coarse node that differs from its representative by more than the
  // thresholds moves its group rigidly. With `refine`, the ancestors of `new_nodes` (level-0
  // indices; radius online_refine_radius around them) and the moved nodes (alone; at most
  // `seed_budget` per level, 0: all, the rest wait in the backlog) are then refined on each
  // level (RefineRegion), so corrections reach the groups' insides and the new node's region
  // as HOG-Man's local re-optimization does; only the nodes so changed are compared one level
  // further down.
  void Propagate(const std::vector<int>& new_nodes, bool refine, int seed_budget,
                 HierarchyStepStats* stats);

  // ---- Refinement (hierarchy_refinement.cc).
  // The coarse node one level up that `n` (level k) represents, or -1.
  int RepresentedBy(int k, int n) const;
  // Optimizes the level-k region within `radius` hops of `centres`, and the nodes `alone`
  // (no hops around them): the nodes one hop further (the boundary) are held, and so are the
  // region's representatives, at their coarse node's pose one level up (the coarse estimate as
  // constraint). `*changed` lists the free nodes.
  Status RefineRegion(int k, const std::vector<int>& centres, int radius,
                      const std::vector<int>& alone, int iterations, std::vector<int>* changed,
                      HierarchyStepStats* stats);
  // One more Build round: coarse factors recomputed from the unions of the current (refined)
  // level 0, the top level optimized, and every level below refined as a whole against its
  // parents (representatives held at their coarse poses), top down. A level whose refinement
  // fails (singular) keeps its estimate, as in Propagate.
  Status BuildRound(HierarchyStepStats* stats);

  // ---- Level graphs (hierarchy.cc).
  // Copies level 0's estimates into graph0 where they differ.
  void SyncGraph0() const;
  // Level k as a PoseGraph (see PoseHierarchy::level).
  const PoseGraph& LevelGraph(int k) const;
};

}  // namespace cairn

#endif  // CAIRN_HIERARCHY_SRC_HIERARCHY_IMPL_H_
