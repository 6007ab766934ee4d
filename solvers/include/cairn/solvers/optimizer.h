#ifndef CAIRN_SOLVERS_OPTIMIZER_H_
#define CAIRN_SOLVERS_OPTIMIZER_H_

#include <string>
#include <vector>

#include "cairn/core/pose_graph.h"
#include "cairn/core/status.h"
#include "cairn/solvers/initial_guess.h"
#include "cairn/solvers/solve_summary.h"

namespace cairn {

struct OptimizerOptions {
  enum class Algorithm {
    kLevenbergMarquardt,
    // Ceres has no plain Gauss-Newton: this is Levenberg-Marquardt with a trust region so large
    // that each step is the Gauss-Newton step; a step that raises the cost is still rejected.
    kGaussNewton,
    kDogleg,
  };
  // Sparse Cholesky of the normal equations, by CHOLMOD (SuiteSparse) or Eigen's SimplicialLDLT.
  enum class SparseLibrary { kSuiteSparse, kEigen };

  // The fill-reducing order of the normal equations' sparse Cholesky: kAuto orders the vertex
  // graph as ChooseEliminationOrder's kAuto does (AMD, or METIS' nested dissection where it pays
  // and has fewer flops) and hands a nested-dissection order to Ceres; kCeres leaves the order
  // to Ceres (AMD inside its sparse library); kNestedDissection always hands Ceres METIS'
  // order. Only CHOLMOD (SparseLibrary::kSuiteSparse) takes a given order: with kEigen, Ceres
  // runs Eigen's AMD and the summary says "ceres".
  enum class Ordering { kAuto, kCeres, kNestedDissection };
  // Who iterates: kAuto is cairn's own sparse Levenberg-Marquardt (Ceres' trust-region steps on
  // normal equations assembled into a fixed pattern, analyzed once by CHOLMOD) wherever it
  // applies: no robust kernel, lm or gn, CHOLMOD with ordering kAuto or kNestedDissection, one
  // thread (it evaluates serially), not verbose; otherwise, and always with kCeres,
  // ceres::Solve.
  enum class Minimizer { kAuto, kCeres };

  // Where the solve starts (initial_guess.h); with align_to_priors a composed guess is moved
  // onto the absolute priors.
  InitialGuess initial_guess = InitialGuess::kAuto;
  bool align_to_priors = true;
  Ordering ordering = Ordering::kAuto;
  Minimizer minimizer = Minimizer::kAuto;
  Algorithm algorithm = Algorithm::kLevenbergMarquardt;
  SparseLibrary sparse_library = SparseLibrary::kSuiteSparse;
  int max_iterations = 100;
  // Levenberg-Marquardt's starting trust region (1 / initial damping, relative to the scaled
  // diagonal of J^T J). cairn starts large, i.e. with Gauss-Newton-like steps, and LM shrinks
  // the region as soon as a step fails; on the datasets this takes several times fewer
  // iterations than Ceres' default 1e4 (docs/benchmarks.md, "What the defaults come from").
  double initial_trust_region_radius = 1e10;
  int num_threads = 1;
  // Ceres' convergence tests (relative cost change, gradient max-norm, relative step size).
  // The relative cost change is Ceres' default 1e-6: from the chordal guess it ends every dataset
  // within 1e-6 of the chi2 reached with 1e-10, and it stops flat problems (ais2klinik's weakly
  // determined corridor: 8 iterations instead of 20); docs/benchmarks.md, "Defaults: no flags".
  // When it stops cairn's minimizer, one chord step (the last factorization, the gradient at the
  // accepted point; no new factorization) takes up the linear-convergence tail it stopped short
  // of, and is kept only if it lowers the cost.
  double function_tolerance = 1e-6;
  double gradient_tolerance = 1e-10;
  double parameter_tolerance = 1e-8;
  bool verbose = false;  // Ceres' per-iteration progress on stdout

  // OK, or which field is out of range.
  Status Validate() const;

  // The defaults, but starting from the graph's estimates as they are: a warm start, or a
  // measurement that fixes the starting point.
  static OptimizerOptions FromEstimates() {
    OptimizerOptions options;
    options.initial_guess = InitialGuess::kEstimates;
    return options;
  }
};

Status ParseAlgorithm(const std::string& name,
                      OptimizerOptions::Algorithm* algorithm);  // lm|gn|dogleg
Status ParseSparseLibrary(const std::string& name,
                          OptimizerOptions::SparseLibrary* library);  // suitesparse|eigen
Status ParseOrdering(const std::string& name,
                     OptimizerOptions::Ordering* ordering);     // auto|ceres|metis
const char* OrderingName(OptimizerOptions::Ordering ordering);  // inverse of ParseOrdering
Status ParseMinimizer(const std::string& name,
                      OptimizerOptions::Minimizer* minimizer);     // auto|ceres
const char* MinimizerName(OptimizerOptions::Minimizer minimizer);  // inverse of ParseMinimizer
const char* AlgorithmName(OptimizerOptions::Algorithm algorithm);  // inverse of ParseAlgorithm
const char* SparseLibraryName(
    OptimizerOptions::SparseLibrary library);  // inverse of ParseSparseLibrary

// One minimizer iteration (iteration 0 is the initial evaluation).
struct IterationRecord {
  int iteration = 0;
  // The objective after the iteration: chi2 (g2o's convention), or with robust kernels the
  // robustified sum of rho(chi2) over factors (OptimizerSummary::final_objective).
  double chi2 = 0.0;
  double seconds = 0.0;  // since Optimize started solving (Ceres' cumulative time)
  bool step_accepted = false;
};

// SolveSummary's iterations are Ceres iterations, its termination Ceres' termination type
// (CONVERGENCE, NO_CONVERGENCE, ...), converged is termination == CONVERGENCE, solve_seconds is
// Ceres' Solve and total_seconds build + solve + write-back.
struct OptimizerSummary : SolveSummary {
  // Vertices held constant to fix the gauge (one per component without absolute factors and
  // without a FIX'd vertex), plus the FIX'd ones.
  std::vector<VertexId> constant_vertices;
  // Gauge vertices of components whose only absolute factors are position priors on too few
  // vertices to fix the rotation (FactorType::position_only): their rotation is held, their
  // position is free.
  std::vector<VertexId> rotation_constant_vertices;
  // What was minimized: sum over factors of rho(e^T * information * e) with each factor's
  // robust kernel (robust_kernel.h); equal to chi2 when no factor has one.
  double initial_objective = 0.0;
  double final_objective = 0.0;
  InitialGuessReport initial_guess;  // where the solve started (initial_chi2 is there)
  std::string ordering;              // "amd", "metis" (OptimizerOptions::kAuto) or "ceres"
  std::string minimizer;             // who iterated: "cairn" or "ceres"
  double ordering_seconds = 0.0;     // choosing it
  double build_seconds = 0.0;        // problem construction
  // Ceres' split of solve_seconds: preprocessing (ordering the Jacobian, symbolic analysis),
  // the minimizer's loop, and within it the linear solves (one per iteration, accepted or not;
  // each forms J^T J and factorizes it).
  double preprocessor_seconds = 0.0;
  double minimizer_seconds = 0.0;
  double linear_solver_seconds = 0.0;
  int linear_solves = 0;
  std::string ceres_report;            // Ceres' FullReport() (empty when cairn iterated)
  std::vector<IterationRecord> trace;  // objective and time after each iteration
};

// Optimizes the graph's estimates in place from options.initial_guess: one Ceres parameter block
// per vertex on its manifold, gauge fixed per component by cairn's gauge rule (gauge.h), sparse
// normal Cholesky in options.ordering. Fails without touching the graph. `summary` may be null.
Status Optimize(PoseGraph* graph, const OptimizerOptions& options, OptimizerSummary* summary);

// chi2 of the current estimates (g2o's convention).
Status ComputeChi2(const PoseGraph& graph, double* chi2);
// Each factor's chi2 at the current estimates, in factor order (robust kernels not applied).
Status ComputeFactorChi2s(const PoseGraph& graph, std::vector<double>* chi2);

}  // namespace cairn

#endif  // CAIRN_SOLVERS_OPTIMIZER_H_
