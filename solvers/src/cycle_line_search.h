#ifndef CAIRN_SOLVERS_SRC_CYCLE_LINE_SEARCH_H_
#define CAIRN_SOLVERS_SRC_CYCLE_LINE_SEARCH_H_

#include <vector>

#include <Eigen/Core>

#include "cairn/solvers/cycle_space_solver.h"
#include "cycle_lagrange.h"
#include "cycle_problem.h"

namespace cairn {
namespace internal {

// The Lagrange method's globalization (CycleSolverOptions::line_search): a backtracking line
// search along `delta` (the Gauss-Newton step from `lin`, multipliers `lambda`, f's directional
// derivative `slope`, chi2 `chi2` at the start) on the l1 exact-penalty merit function, with a
// second-order correction through `ldlt` (the factorization of C H^-1 C^T at `lin`). `*nu`, the
// penalty weight, never decreases. On success the edges sit at the accepted point, `*new_chi2`
// is their chi2 and `*alpha` the step length; false (edges restored) when no step length passes.
bool MeritLineSearch(const LagrangeLinearization& lin, const ReducedLdlt& ldlt,
                     const Eigen::VectorXd& lambda, const std::vector<SmallVector>& delta,
                     double slope, double chi2, CycleProblem* problem, double* nu, double* new_chi2,
                     double* alpha, CycleSolverSummary* summary);

}  // namespace internal
}  // namespace cairn

#endif  // CAIRN_SOLVERS_SRC_CYCLE_LINE_SEARCH_H_
