#ifndef CAIRN_SOLVERS_GRADUATED_NON_CONVEXITY_H_
#define CAIRN_SOLVERS_GRADUATED_NON_CONVEXITY_H_

#include <cstddef>
#include <string>
#include <vector>

#include "cairn/core/pose_graph.h"
#include "cairn/core/status.h"
#include "cairn/solvers/optimizer.h"
#include "cairn/solvers/solve_summary.h"

namespace cairn {

// Graduated non-convexity (Yang, Antonante, Tzoumas and Carlone, "Graduated Non-Convexity for
// Robust Spatial Perception", RA-L 2020) over a graph's loop closures: a robust loss whose
// surrogate starts convex and is tightened step by step, each step a weighted least-squares
// solve warm-started from the last (one problem, one CHOLMOD analysis for all of them, cairn's
// minimizer). Loop closures (binary factors between non-consecutive ids, ClassifyEdge) may be
// outliers; every other factor (odometry, priors) is trusted with weight 1.
struct GncOptions {
  enum class Loss {
    // Truncated least squares: min(chi2, c^2). mu grows by `mu_factor` from
    // c^2 / (2 max chi2 - c^2) until every weight is 0 or 1 (within weight_tolerance).
    kTruncatedLeastSquares,
    // Geman-McClure: c^2 chi2 / (c^2 + chi2). mu falls by `mu_factor` from 2 max chi2 / c^2
    // to 1.
    kGemanMcClure,
  };
  Loss loss = Loss::kTruncatedLeastSquares;
  // c^2 of a factor: the chi-square quantile of its error size at this probability (an inlier's
  // chi2 is below it with this probability).
  double inlier_probability = 0.99;
  double mu_factor = 1.4;  // the published schedule's step
  int max_steps = 100;     // weighted solves after the first, unweighted one
  double weight_tolerance = 1e-4;
  // Each weighted solve: at most this many iterations (a warm start needs few).
  int iterations_per_step = 10;
  // Where the first solve starts: kOdometry composes the poses along the trusted factors only
  // (a spanning tree of odometry and priors: no loop closure can poison it); kEstimates takes
  // the graph's estimates as they are.
  enum class Start { kOdometry, kEstimates };
  Start start = Start::kOdometry;
  // After the last step, solve the kept factors (trusted and kept closures) alone from
  // Optimize's default guess (chordal unless GNC's estimate has the lower chi2) to convergence.
  bool refine_kept = true;

  Status Validate() const;
};

Status ParseGncLoss(const std::string& name, GncOptions::Loss* loss);  // tls|gm
const char* GncLossName(GncOptions::Loss loss);

struct GncSummary : SolveSummary {
  // Per factor: its final weight (1 for the trusted ones).
  std::vector<double> weights;
  // The loop closures GNC rejects and keeps, as factor indices: kept from the loss's weight at
  // its threshold (TLS 1/2, Geman-McClure 1/4: chi2 <= c^2 at mu = 1).
  std::vector<size_t> rejected;
  std::vector<size_t> kept;
  int steps = 0;  // weighted solves (the first, unweighted one not counted)
  double final_mu = 0.0;
  // chi2 of the kept factors (trusted and kept closures) at the result; final_chi2 is all
  // factors' (outliers included), initial_chi2 all factors' at the start.
  double kept_chi2 = 0.0;
};

// Optimizes `graph`'s estimates in place with GNC; fails without touching the graph. A graph
// without loop closures is solved plainly (no step).
Status OptimizeGnc(PoseGraph* graph, const GncOptions& options, GncSummary* summary);

}  // namespace cairn

#endif  // CAIRN_SOLVERS_GRADUATED_NON_CONVEXITY_H_
