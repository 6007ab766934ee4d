#ifndef CAIRN_SOLVERS_CYCLE_BASIS_H_
#define CAIRN_SOLVERS_CYCLE_BASIS_H_

#include <string>
#include <vector>

#include "cairn/core/pose_graph.h"
#include "cairn/core/status.h"

namespace cairn {

// One step of a loop or path: factor `factor` (an index into graph.factors()) traversed from its
// vertices[0] to its vertices[1] (`forward`) or against it. Its relative pose is
// Y = X_0^-1 * X_1 forward and Y^-1 backward.
struct CycleStep {
  int factor = -1;
  bool forward = true;
};

// A cycle basis of the graph's binary factors (Kelly & Unnikrishnan): a breadth-first
// spanning forest grown from each component's gauge root (gauge.h: its FIX'd vertex of lowest
// id, else its lowest id), and one loop per binary factor not in the forest, L = E - N + C.
//
// Loop l starts and ends at loop_factor's vertices[0] = a: it first traverses its loop factor
// forward (a -> b), then returns from b to a: up the tree to the lowest common ancestor and
// down (kFundamental), or along a shortest path (kShortCycles, below). A loop never repeats a
// factor. The product of the steps' relative poses, in order, is the identity for consistent
// poses.
//
// Only binary factors take part; unary factors (absolute priors) are skipped, they close no
// cycle. Multi-edges between one pair are loops of two steps. kFundamental: O(E + total loop
// length).
struct CycleBasis {
  std::vector<int> roots;          // vertex index (into vertices()) of each component's root
  std::vector<int> component;      // per vertex index: its component (-1: in no binary factor)
  std::vector<int> parent_factor;  // per vertex index: the tree factor to its parent, or -1
  std::vector<int> parent_vertex;  // per vertex index: its parent's index, or -1
  std::vector<int> depth;          // per vertex index: tree depth (roots 0)
  // Per vertex index: traversing parent_factor from this vertex to its parent is forward (the
  // factor's vertices[0] is this vertex).
  std::vector<bool> up_is_forward;
  std::vector<int> bfs_order;     // reached vertex indices, each after its parent
  std::vector<int> tree_factors;  // factor indices of the spanning forest (N - C of them)
  std::vector<int> loop_factors;  // loop_factors[l] closes loop l
  std::vector<std::vector<CycleStep>> loops;

  // The tree path from vertex index `from` to `to` (same component): the steps whose relative
  // poses compose to X_from^-1 * X_to. Empty when from == to; false if not in one tree.
  bool TreePath(int from, int to, std::vector<CycleStep>* steps) const;
};

enum class CycleBasisKind {
  // Each loop factor closed by its tree path (above): O(E + total loop length). The loops are
  // long and overlap near the roots, so with many loops C H^-1 C^T is nearly dense.
  kFundamental,
  // The same forest and loop factors, each loop closed by a shortest path (fewest steps, BFS)
  // through the forest and the loop factors closed before it, taken in order of their tree-path
  // length (ties by factor index). Every loop holds one loop factor that no earlier loop holds,
  // so the loops stay independent (a basis of the same cycle space) and each is a simple cycle,
  // never longer than its fundamental one. Closing them closes every fundamental loop too: by
  // induction in that order, each loop's extra steps are tree paths and loops already closed.
  // One BFS per loop, over the vertices nearer to its far end than its length: worst case
  // O(L E), in practice small balls (docs/benchmarks.md, "Cycle bases").
  kShortCycles,
};

// Fails on a factor with more than two vertices (a hyperedge has no such basis).
Status BuildCycleBasis(const PoseGraph& graph, CycleBasis* basis,
                       CycleBasisKind kind = CycleBasisKind::kFundamental);

// "fundamental" | "short"; InvalidArgument naming the choices otherwise.
Status ParseCycleBasisKind(const std::string& name, CycleBasisKind* kind);
const char* CycleBasisKindName(CycleBasisKind kind);

}  // namespace cairn

#endif  // CAIRN_SOLVERS_CYCLE_BASIS_H_
