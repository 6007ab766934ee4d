#ifndef CAIRN_SOLVERS_SOLVE_SUMMARY_H_
#define CAIRN_SOLVERS_SOLVE_SUMMARY_H_

#include <string>

namespace cairn {

// What every solver reports (Optimize, OptimizeCycleSpace, SolveHierarchical); each solver's
// summary adds its own fields. chi2 is g2o's convention (sum of e^T * information * e, twice
// Ceres' cost), without robust kernels, so it compares across solvers and kernels.
struct SolveSummary {
  int vertices = 0;
  int factors = 0;
  int components = 0;  // connected components through factors of two or more vertices
  double initial_chi2 = 0.0;
  double final_chi2 = 0.0;
  int iterations = 0;          // the solver's own iterations, the initial evaluation not counted
  double solve_seconds = 0.0;  // the iterations
  double total_seconds = 0.0;  // everything, from the graph in to the estimates written back
  // CONVERGENCE, NO_CONVERGENCE, FAILURE, or a solver's own (see its summary).
  std::string termination;
  bool converged = false;  // the solver's convergence test fired
};

}  // namespace cairn

#endif  // CAIRN_SOLVERS_SOLVE_SUMMARY_H_
