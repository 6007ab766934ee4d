#ifndef CAIRN_HIERARCHY_HIERARCHY_H_
#define CAIRN_HIERARCHY_HIERARCHY_H_

#include <memory>
#include <vector>

#include "cairn/core/factor.h"
#include "cairn/core/factor_registry.h"
#include "cairn/core/pose_graph.h"
#include "cairn/core/status.h"
#include "cairn/core/vertex.h"
#include "cairn/hierarchy/hierarchy_options.h"
#include "cairn/solvers/covariance.h"
#include "cairn/solvers/optimizer.h"

namespace cairn {

// What one Update (or Build, PropagateCorrections, RefineAround) did.
struct HierarchyStepStats {
  int new_vertices = 0;             // level-0 vertices processed
  int new_groups = 0;               // coarse nodes founded, all levels
  int coarse_edges_recomputed = 0;  // coarse edges and coarse priors (re)computed, all levels
  // The top level was optimized: it changed (incremental_top_level), or its chi2 rose.
  bool top_level_optimized = false;
  int top_level_iterations = 0;  // Gauss-Newton iterations run on the top level
  // The top level's chi2 after the step, from the Gauss-Newton top level (Build, and Update
  // without incremental_top_level, which tracks it per coarse edge to see it rise); NaN after an
  // Update with incremental_top_level, which does not evaluate the whole level. With robust
  // coarse edges it is the robust objective (sum of rho), not ComputeChi2's plain chi2.
  double top_level_chi2 = 0.0;
  int groups_moved = 0;           // groups moved rigidly by propagation, all levels
  int level0_vertices_moved = 0;  // level-0 vertices those moves touched
  int refined_vertices = 0;       // level-0 vertices refined (online refinement, RefineAround)
  double seconds = 0.0;           // wall time of the call
  // Update only: where that wall time went (grouping and coarse edges; the top level's chi2
  // check and optimization; propagation and online refinement).
  double grouping_seconds = 0.0;
  double top_level_seconds = 0.0;
  double propagation_seconds = 0.0;
};

// Which coarse node a node belongs to one level up.
struct GroupMembership {
  VertexId node = 0;   // id at level k
  VertexId group = 0;  // id of its coarse node at level k + 1 (= its representative's id)
  int hops_to_representative = 0;  // along group members' edges, < group distance
};

// Consistency of the coarse levels (HOG-Man's Table I): for one representative, its marginal
// covariance from the coarse level only vs. from the full level-0 problem (each linearized at its
// own optimum, same gauge vertex).
struct ConsistencyEntry {
  VertexId id = 0;  // the representative (its id is the coarse node's id)
  // Probability mass of N(0, full) outside the coarse 3-sigma ellipsoid (coarse overconfident).
  double full_mass_outside_coarse = 0.0;
  // Fraction of the coarse 3-sigma ellipsoid's volume outside the full 3-sigma ellipsoid
  // (coarse too conservative).
  double coarse_volume_outside_full = 0.0;
};

// "3-sigma" is the 99.73% chi-square quantile for the vertex's tangent dimension (3 or 6). Both
// numbers are Monte Carlo estimates (HierarchyOptions::consistency_samples, fixed seed):
// the first samples N(0, full), the second samples uniformly inside the coarse ellipsoid. The
// ellipsoids are compared centred (covariance shape only; the means are the estimates' business).
struct ConsistencyReport {
  int level = 0;
  std::vector<ConsistencyEntry> entries;  // one per coarse node with a non-gauge covariance
  double mean_full_mass_outside_coarse = 0.0;
  double mean_coarse_volume_outside_full = 0.0;
  double full_chi2 = 0.0;  // chi2 of the optimized level-0 copy the full marginals came from
  // chi2 of the coarse level at the hierarchy's estimate, and of the optimized coarse copy the
  // coarse marginals came from.
  double coarse_chi2_at_estimate = 0.0;
  double coarse_chi2 = 0.0;
  bool converged = true;  // both optimizations (full and coarse copies) converged
};

// The HOG-Man hierarchy manager (Grisetti, Kuemmerle, Stachniss, Frese, Hertzberg, ICRA 2010).
//
// Level 0 is the input graph. A level-k node (k > 0) is a group of connected level-(k-1) nodes;
// its id is the id of its representative (the group's founder, a member), so a coarse node's id
// is also a level-0 vertex id. Every level is an ordinary cairn pose graph whose relative
// factors are EDGE_SE2 / EDGE_SE3:QUAT coarse edges (see coarse_edge.h).
//
// Online use, as a front-end would:
//   AddVertex(id, estimate); AddFactor(f) ...; Update(&stats);   // once per new pose
// Update groups the new vertices (recursively up the levels), recomputes only the coarse edges
// whose groups' insides changed, updates the top level (by default the exact incremental
// optimizer, told only what changed), moves groups rigidly top-down only where a coarse node
// and its representative one level down differ by more than the propagation thresholds, and
// refines the new vertex's region and the moved nodes on each level (HierarchyOptions). Level 0
// is never optimized as a whole by Update; RefineAround gives a locally consistent map around a
// vertex, OptimizeLevel0 the best map.
//
// Priors: an absolute factor at level 0 (EDGE_PRIOR_*, *_XYZ_PRIOR, any is_absolute type)
// becomes, for the group holding its vertex, a coarse pose prior on the group's node (its
// members, their internal relative factors and all their absolute factors optimized with
// nothing held; ComputeCoarsePrior), and so on up. When a group's absolute factors do not pin
// it (a single position-only prior) no coarse prior is made: that prior acts at level 0 only
// (RefineAround, OptimizeLevel0). A component without a coarse prior holds its lowest-id node at
// each coarse level (cairn's gauge rule).
// Disconnected input: groups never span components, so each component is its own hierarchy with
// its own gauge. A single vertex is one node on every level.
// Robust kernels: a level-0 factor's kernel (Factor::robust) applies in every local solve
// (refinement, the unions of coarse edges: iteratively reweighted, as the incremental optimizer
// does) and, through the coarse edges, at the top: a coarse edge whose factors joining its two
// groups all carry kernels carries the first one's (a lone loop closure between two groups is
// their coarse edge; with several, the first one's kernel, its width then against the coarse
// edge's information). Coarse priors carry no kernel, and the public ComputeCoarseEdge and
// ComputeCoarsePrior ignore kernels. A union a Tukey kernel leaves singular (zero weight on its
// only link) keeps its previous coarse edge. OptimizeLevel0 solves with the kernels as Optimize
// does.
class PoseHierarchy {
 public:
  // `registry` must hold the built-in factor types (RegisterBuiltinFactors); not owned, must
  // outlive the hierarchy. Fails on invalid options or a registry without the coarse tags.
  static Status Create(const HierarchyOptions& options, VertexKind kind,
                       const FactorRegistry* registry, std::unique_ptr<PoseHierarchy>* out);
  ~PoseHierarchy();
  PoseHierarchy(const PoseHierarchy&) = delete;
  PoseHierarchy& operator=(const PoseHierarchy&) = delete;

  // Level-0 insertion. AddVertex fails on a duplicate id or a non-finite estimate (AmbientSize
  // values of the hierarchy's kind; SE3 quaternions renormalized). AddFactor fails as
  // PoseGraph::AddFactor does (unknown tag, missing vertex, wrong kind, bad information ...).
  // Both only queue the change; Update applies it.
  Status AddVertex(VertexId id, const double* estimate);
  Status AddFactor(const Factor& factor);
  // Applies the queued insertions (items 3 and 4). `stats` may be null. Fails when the top
  // level's optimization does (singular: a node its factors do not determine); the insertions
  // stay applied and the step's corrections are not propagated; with incremental_top_level
  // the next Update tries the top level again.
  Status Update(HierarchyStepStats* stats);

  // Batch: inserts every vertex of `graph` (ascending id, each with its factors to earlier
  // vertices) into an empty hierarchy, then optimizes the top level (build_top_level_iterations),
  // propagates corrections down and refines every level against its parents (one top-down sweep
  // of online_refine_iterations); then build_rounds - 1 more rounds, each recomputing every
  // coarse factor from the refined level 0, optimizing the top level and refining every level
  // below as a whole against its parents. FIX'd vertices stay fixed in OptimizeLevel0.
  Status Build(const PoseGraph& graph, HierarchyStepStats* stats);

  // Top-down corrections on their own: compares every coarse node with its representative one level
  // down, top to bottom, and moves groups rigidly where a threshold is crossed (Update calls it).
  Status PropagateCorrections(HierarchyStepStats* stats);

  // Local refinement: optimizes the level-0 region within `radius` hops of `id` (radius < 0: the
  // option's refine_radius), holding constant the representatives in it (at their coarse poses) and
  // the region's boundary (vertices just outside that share a factor with it).
  Status RefineAround(VertexId id, int radius, HierarchyStepStats* stats);

  // Final full pass: optimizes level 0 as a whole with cairn::Optimize (`options`), then
  // puts every coarse node on its representative and recomputes every coarse factor, bottom up
  // (linearized at the optimum, or by HOG-Man's union iterations:
  // HierarchyOptions::final_pass_summarizes_optimum). A level 0 without factors (a single
  // vertex) is left as it is. `summary` may be null.
  Status OptimizeLevel0(const OptimizerOptions& options, OptimizerSummary* summary);

  // Sets a node's pose at `level` (e.g. a relocalized coarse node) without propagating.
  Status SetNodePose(int level, VertexId id, const double* estimate);

  VertexKind kind() const;
  const HierarchyOptions& options() const;
  int num_levels() const;
  // Level k as an ordinary cairn graph (level 0: the inserted graph; k > 0: coarse nodes,
  // coarse edges and coarse priors). Includes every applied insertion (not queued ones). Built
  // on demand and cached until the hierarchy changes; the reference is valid until then.
  const PoseGraph& level(int k) const;
  int num_nodes(int k) const;
  // The estimate (AmbientSize values) of node `id` at level k, or null.
  const double* NodeEstimate(int k, VertexId id) const;
  // For every node of level k < num_levels() - 1, its coarse node at level k + 1, in insertion
  // order.
  std::vector<GroupMembership> Groups(int k) const;
  // Members (level-k ids) of coarse node `group` at level k + 1; empty if unknown.
  std::vector<VertexId> GroupMembers(int k, VertexId group) const;
  // The coarse node at `level` (>= 1) holding level-0 vertex `id`; false if unknown.
  bool AncestorAt(VertexId id, int level, VertexId* ancestor) const;

  // Marginal covariances of level-k nodes from level k's sparse graph only
  // (ComputeMarginalCovariances on level(k); same coordinates and gauge rules). Empty ids: all.
  Status ComputeLevelCovariances(int k, const std::vector<VertexId>& ids,
                                 std::vector<VertexCovariance>* out) const;
  // Consistency report: compares, for every node of `level` (>= 1), the coarse marginal with the
  // marginal of its representative in the full problem, each at its own optimum (copies of level 0
  // and of level `level`, optimized with `full_options`; the hierarchy is not changed). Both
  // problems hold the same gauge vertex per component (its lowest-id coarse node) unless they have
  // priors.
  Status ComputeConsistencyReport(int level, const OptimizerOptions& full_options,
                                  ConsistencyReport* report) const;

 private:
  struct Impl;
  explicit PoseHierarchy(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

}  // namespace cairn

#endif  // CAIRN_HIERARCHY_HIERARCHY_H_
