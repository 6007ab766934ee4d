#ifndef CAIRN_SOLVERS_CYCLE_SPACE_SOLVER_H_
#define CAIRN_SOLVERS_CYCLE_SPACE_SOLVER_H_

#include <array>
#include <string>
#include <vector>

#include "cairn/core/pose_graph.h"
#include "cairn/core/status.h"
#include "cairn/core/vertex.h"
#include "cairn/solvers/cycle_basis.h"
#include "cairn/solvers/solve_summary.h"

namespace cairn {

// A path equation (Kelly & Unnikrishnan): the relative pose X_from^-1 * X_to, composed along the
// spanning tree's path, must equal `reference` (e.g. a surveyed pose: with `from` the gauge
// vertex, it anchors `to`). A hard constraint, like a loop.
struct PathEquation {
  VertexId from = 0;
  VertexId to = 0;
  std::array<double, kMaxVertexAmbientSize> reference{};  // ambient layout of the vertices' kind
};

struct CycleSolverOptions {
  enum class Method {
    // The paper's constrained Gauss-Newton: per iteration the L-sized system C H^-1 C^T for the
    // Lagrange multipliers (sparse LDLT, AMD), then the block-diagonal update of each edge;
    // globalized by the merit line search below (`line_search`).
    kLagrange,
    // An augmented-Lagrangian outer loop around Ceres (edge priors + loop-cycle factors).
    kAugmentedLagrangian,
  };
  // Where the edge relative poses start: at their measurements (the paper's choice: priors at
  // zero, loops open) or at X_a^-1 X_b of the graph's current estimates (loops closed).
  enum class Start { kMeasurements, kEstimates };
  Method method = Method::kLagrange;
  Start start = Start::kMeasurements;
  // The loops to enforce (cycle_basis.h). Short cycles keep C H^-1 C^T sparse where loops
  // are many: two loops are coupled only when they share an edge.
  CycleBasisKind basis = CycleBasisKind::kShortCycles;
  // Lagrange: globalize each Gauss-Newton step with a backtracking line search on the l1 exact
  // penalty merit phi(x) = chi2 / 2 + nu ||c(x)||_1, nu >= 1.1 ||lambda||_inf (non-decreasing):
  // Armijo (1e-4) on phi's directional derivative, halving the step; a rejected full step first
  // tries a second-order correction (one more solve with the same factorization, against the
  // Maratos effect). Without it the full step overshoots on graphs far from closed loops
  // (smallGrid3D from its measurements diverges). false: always the full step (the paper's).
  bool line_search = true;
  int max_iterations = 100;            // Gauss-Newton iterations, or augmented-Lagrangian rounds
  int max_inner_iterations = 50;       // augmented Lagrangian: Ceres iterations per round
  double constraint_tolerance = 1e-9;  // every loop / path error entry (m, rad or q.vec) below it
  // Lagrange: and the relative chi2 change of the last iteration (the augmented Lagrangian's
  // rounds stop at a relative change of 1e-9).
  double function_tolerance = 1e-12;
  // Lagrange: STALLED (below) only once the worst loop error is under this (m, rad or q.vec):
  // the round-off floor of very long loops lies far below it, a solver creeping at larger
  // errors runs on to max_iterations (NO_CONVERGENCE).
  double stall_tolerance = 1e-6;
  std::vector<PathEquation> path_equations;
  // Lagrange: refuse (FailedPrecondition, with the numbers) when forming C H^-1 C^T takes more
  // than this many d x d block products per iteration, i.e. when loops overlap so much that the
  // reduced system is dense: ~L^2/2 blocks for L loops sharing the edges near the BFS root.
  double max_reduced_products = 5e7;
  // Lagrange: and when C H^-1 C^T stores more entries than this (its LDLT then costs tens of
  // seconds per iteration).
  double max_reduced_nonzeros = 1e7;
  Status Validate() const;
};

Status ParseCycleMethod(const std::string& name,
                        CycleSolverOptions::Method* method);  // lagrange|augmented_lagrangian
const char* CycleMethodName(CycleSolverOptions::Method method);

// SolveSummary's factors are the relative-pose factors (the edge variables), its chi2 the
// vertex-space chi2 of the estimates before and after, its iterations Gauss-Newton iterations or
// augmented-Lagrangian rounds. Its termination: CONVERGENCE, NO_CONVERGENCE, FAILURE (non-finite
// step, or the line search found no decrease) or, Lagrange, STALLED: chi2 flat and the worst loop
// error below stall_tolerance but above constraint_tolerance, not down by 10% for three
// iterations (its round-off floor; max_loop_residual says where).
struct CycleSolverSummary : SolveSummary {
  int edges = 0;           // edge variables (= factors: every factor is a relative pose)
  int loops = 0;           // L = E - N + C
  int path_equations = 0;  // given ones plus one per FIX'd vertex that is not its component's root
  long long loop_steps = 0;          // total length of the loops and paths
  long long reduced_nonzeros = 0;    // Lagrange: stored entries of C H^-1 C^T (lower triangle)
  int inner_iterations = 0;          // augmented Lagrangian: Ceres iterations in all rounds
  int line_search_steps = 0;         // Lagrange: step halvings of the line search, all iterations
  int second_order_corrections = 0;  // Lagrange: accepted second-order corrected steps
  int merit_evaluations =
      0;  // Lagrange: trial points the line search evaluated (O(E + loop steps) each)
  double line_search_seconds = 0.0;  // Lagrange: in those evaluations (part of solve_seconds)
  double edge_chi2 = 0.0;            // the cycle-space objective: sum of edge prior chi2
  double max_loop_residual = 0.0;    // max |entry| of every loop and path error at the end
  double basis_seconds = 0.0;        // cycle basis
};

// Optimizes `graph` in cycle space (Kelly & Unnikrishnan): one variable per relative-pose factor
// (its relative pose Y, with the factor's own cost as prior: the registered EDGE_SE2 /
// EDGE_SE3:QUAT cost with X_a = identity, X_b = Y, so the objective is the vertex-space chi2 and
// the optimum is the same), one hard loop equation per non-tree edge of a BFS spanning forest
// (cycle_basis.h), and the path equations. Absolute poses are then composed along the forest;
// each component's root (its FIX'd vertex, else lowest id) keeps its pose, other FIX'd vertices
// are held by path equations. Fails without touching the graph on invalid options, an empty
// graph, factors that are not EDGE_SE2 / EDGE_SE3:QUAT (absolute priors and custom factors:
// use the vertex-space Optimize), robust kernels, mixed SE2/SE3, or a bad path equation.
Status OptimizeCycleSpace(PoseGraph* graph, const CycleSolverOptions& options,
                          CycleSolverSummary* summary);

}  // namespace cairn

#endif  // CAIRN_SOLVERS_CYCLE_SPACE_SOLVER_H_
