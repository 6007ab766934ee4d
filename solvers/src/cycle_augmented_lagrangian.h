#ifndef CAIRN_SOLVERS_SRC_CYCLE_AUGMENTED_LAGRANGIAN_H_
#define CAIRN_SOLVERS_SRC_CYCLE_AUGMENTED_LAGRANGIAN_H_

#include "cairn/solvers/cycle_space_solver.h"
#include "cycle_problem.h"

namespace cairn {
namespace internal {

// (b) The augmented-Lagrangian method (CycleSolverOptions::Method::kAugmentedLagrangian) on
// `problem`, in place; summary->edge_chi2 is the edge priors' chi2 after the last round.
void SolveAugmentedLagrangian(const CycleSolverOptions& options, CycleProblem* problem,
                              CycleSolverSummary* summary);

}  // namespace internal
}  // namespace cairn

#endif  // CAIRN_SOLVERS_SRC_CYCLE_AUGMENTED_LAGRANGIAN_H_
