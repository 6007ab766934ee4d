#ifndef CAIRN_HIERARCHY_HIERARCHY_OPTIONS_H_
#define CAIRN_HIERARCHY_HIERARCHY_OPTIONS_H_

#include <cstdint>
#include <vector>

#include "cairn/core/status.h"

namespace cairn {

// Options of the HOG-Man hierarchy manager (Grisetti et al., ICRA 2010). Defaults follow the
// paper and the original HOG-Man code where they exist, but for the online settings measured
// closer to the optimum at little cost: the propagation thresholds, the refinement of moved
// level-0 groups and of the new node's 2-hop region, and the exact incremental top level.
struct HierarchyOptions {
  // Number of levels including level 0 (the input graph). 1 means no coarse level at all.
  int levels = 3;
  // group_distance[k] forms level k+1 from level k: a level-k node joins the group of a
  // neighbouring node whose hop distance (inside its group, along level-k edges) to the group's
  // representative is below group_distance[k]; otherwise it founds a new group. So every member
  // is within group_distance[k] hops of its representative. Size must be levels - 1 (or empty:
  // every level uses default_group_distance).
  std::vector<int> group_distance;
  int default_group_distance = 2;  // HOG-Man: a group is the 2-hop ball around its root

  // Lazy propagation (item 4): a coarse node whose pose differs from its representative's one
  // level down by more than either threshold moves its group rigidly. Metres / radians.
  // HOG-Man's 5 cm / 2 degrees leave level 0 online at 1.5-41x the optimum's chi2 on the
  // datasets measured; 5 mm / 0.2 degrees with the moved level-0 groups refined
  // (refine_moved_from_level 0) and the other online defaults much closer (docs/benchmarks.md,
  // "Hierarchy (online)").
  double propagation_translation = 0.005;
  double propagation_rotation = 0.0034906585039886591;  // 0.2 degrees

  // Gauss-Newton iterations for a coarse edge's sub-problem (union of two groups). HOG-Man: 5.
  int coarse_edge_iterations = 5;
  // The final pass (PoseHierarchy::OptimizeLevel0) recomputes every coarse factor from the
  // optimized level 0. true: each is linearized at that optimum with its mean the optimum's
  // relative pose (no iterations on the union), so every coarse level summarizes the best
  // estimate of the full problem and sits at its own optimum. false: HOG-Man's recomputation,
  // coarse_edge_iterations on each union from the optimum; a union's own optimum ignores the rest
  // of the graph, and in 3D with weak rotation information (sphere_mednoise, 1 rad per edge) it
  // is far enough from the full optimum that the coarse marginals, linearized there, are
  // overconfident (docs/benchmarks.md, "Coarse vs full marginals").
  bool final_pass_summarizes_optimum = true;
  // Online (Update), the top level's solver. true: the exact incremental optimizer
  // (IncrementalOptimizer, the library's incremental API) keeps the top level factorized and
  // is told only what each step changed (new coarse nodes, new and recomputed coarse factors):
  // updates, downdates and re-eliminations of the rows they touch instead of a factorization
  // of the whole level (its triangular solves still span it). false: HOG-Man's, Gauss-Newton on
  // the whole top level whenever its chi2 rose (online_top_level_tolerance).
  bool incremental_top_level = true;
  // Its IncrementalOptions::relinearize_threshold (metres / radians). The top level is a summary
  // of level 0 whose own error exceeds such steps: 5 cm instead of the exact API's 5 mm changed
  // level 0's online chi2 by 0.2% or less and the time per step by -12% (w10000) to -43%
  // (sphere2500, the first 20,000 steps of a 100,000-pose Manhattan). A one-level hierarchy's top
  // is level 0 itself and uses the exact API's threshold. A recomputed coarse prior at the top
  // is a removed prior to the optimizer: that step refactorizes the level whole.
  double top_level_relinearize_threshold = 0.05;
  // Online: a recomputed coarse factor is passed on (to the level above, whose coarse factors
  // over it then count as stale, and with incremental_top_level to the top level's optimizer)
  // only when it differs from the version last passed on by more than this Kullback-Leibler
  // divergence (nats; KL(passed on || recomputed) of the Gaussians the two state about their
  // vertices' relative pose or, for a prior, pose; CoarseFactorDivergence). The level itself
  // always holds the new one. Each recomputation is compared with the version passed on, never
  // the last one, so one factor's changes do not add up over time; a coarse factor one level up
  // summarizes several of them and can differ from its recomputation by their sum. 0: every
  // recomputation is passed on; infinity: none (the level above and the optimizer then keep
  // the versions they were built from or recomputed with for other reasons). 0.01 left the six
  // replays' level-0 chi2 within 0.4% of 0's and took 2-18% off their time (docs/benchmarks.md,
  // "Hierarchy (online)").
  double coarse_factor_change = 0.01;
  // Online Gauss-Newton iterations on the top level per Update at most (0: the top level is
  // not optimized online). HOG-Man: 3, after an insertion that raised its chi2.
  int top_level_iterations = 3;
  // Gauss-Newton iterations of the top level in a batch Build (the whole problem is new).
  int build_top_level_iterations = 20;
  // Online (Update) without incremental_top_level: the top level's run stops once an iteration
  // lowers its chi2 by less than this fraction (Build and the other runs use
  // relative_chi2_tolerance). The top is re-optimized, warm-started, whenever its chi2 rises, so
  // polishing it to 1e-9 each time buys nothing: 1e-6 saved a quarter of the top level's
  // iterations on the online replays and left level 0 as close to the optimum.
  double online_top_level_tolerance = 1e-6;
  // Rounds of a batch Build. 1: one bottom-up pass of coarse factors from the input estimates,
  // the top level optimized, one top-down sweep (corrections propagated, online refinement).
  // Each further round recomputes every coarse factor from the refined level 0, optimizes the
  // top level and refines each level below as a whole against its parents
  // (build_top_level_iterations each), so the coarse factors come from better linearization
  // points; each round brings level 0 after Build much closer to the optimum on the noisy
  // spheres (docs/benchmarks.md, "Coarse vs full marginals").
  int build_rounds = 3;
  // Online (Update): after the rigid moves, the new node's region (its ancestor on each level
  // and the nodes within online_refine_radius hops) and each level's moved nodes (alone) are
  // re-optimized with the boundary and the representatives held (HOG-Man re-optimizes the
  // region around the new node on each level, 3 iterations); iterations 0: rigid moves only.
  // Defaults: radius 2, 1 iteration: on the replays measured, radius 0 -> 2 brings level 0
  // from 1.12x to 1.10x the optimum's chi2 on city10000, 1.34x -> 1.03x on parking-garage and
  // 1.94x -> 1.06x on sphere_mednoise for up to 10% more time per step (docs/benchmarks.md,
  // "Hierarchy (online)").
  int online_refine_radius = 2;
  int online_refine_iterations = 1;
  // Moved groups are refined on levels >= this one; the new vertex's region always is. 0 (the
  // default): level 0 too, so a correction reaches the poses inside a group. 1: level-0 groups
  // keep their shape when moved (HOG-Man's rigid moves), cheaper and further from the optimum.
  int refine_moved_from_level = 0;
  // Per-step budget of moved nodes refined per level (the new vertex's ancestors come on top);
  // the rest wait in a per-level backlog, oldest first, for the next steps. Bounds the step
  // after a big loop closure, which moves hundreds of groups at once. 0: no budget.
  int online_refine_max_seeds = 64;
  // RefineAround: hop radius of the level-0 region (when the call passes radius < 0) and
  // Gauss-Newton iterations.
  int refine_radius = 3;
  int refine_iterations = 3;
  // A Gauss-Newton run stops early when the relative chi2 decrease of an iteration is below this.
  double relative_chi2_tolerance = 1e-9;

  // Consistency report (item 6): Monte Carlo samples per representative and the fixed seed.
  int consistency_samples = 20000;
  uint64_t consistency_seed = 20100503;

  // Distance used to form level k+1 from level k (k in [0, levels - 2]).
  int GroupDistance(int k) const {
    return group_distance.empty() ? default_group_distance : group_distance[k];
  }
  // OK, or which field is out of range.
  Status Validate() const;
};

}  // namespace cairn

#endif  // CAIRN_HIERARCHY_HIERARCHY_OPTIONS_H_
