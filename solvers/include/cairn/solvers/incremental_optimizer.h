#ifndef CAIRN_SOLVERS_INCREMENTAL_OPTIMIZER_H_
#define CAIRN_SOLVERS_INCREMENTAL_OPTIMIZER_H_

#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include <Eigen/Core>

#include "cairn/core/factor.h"
#include "cairn/core/factor_registry.h"
#include "cairn/core/pose_graph.h"
#include "cairn/core/status.h"
#include "cairn/core/vertex.h"

namespace cairn {

// The exact incremental counterpart of Optimize, for a front-end that needs the map after every
// step (like iSAM's and iSAM2's update): vertices and factors are added (and removed, e.g. a
// retracted loop closure) between calls to Update, which starts from the last estimate and
// changes only what the new data touches.
//
// How (iSAM, Kaess et al. 2008, on CHOLMOD's sparse modifications, Davis & Hager): the
// Gauss-Newton normal equations J^T J dx = -J^T r at a linearization point are kept factorized
// as L D L^T. A new factor is a low-rank update of that factorization, a new vertex a new row at
// the end of the elimination order, a removed factor a downdate; a variable whose step exceeds
// `relinearize_threshold` is relinearized (its factors downdated at the old point, updated at
// the new one, or the factor's rows they change re-eliminated in place: those of their
// variables and above them in the elimination tree; when that would cost more than
// `refactorize_fraction` of a whole factorization's flops, the system is factorized whole at
// the current estimate in a fresh order, its gauge kept). A refresh (the gauge chosen anew by
// gauge.h's rule, a fill-reducing order, a full factorization at the current estimate)
// replaces the modifications when they cannot express the change: components joined or split, a
// new component, a prior on a component its gauge vertex holds, a vertex with a lower id than
// its component's gauge vertex or a FIX'd one joining it, a removed vertex or prior, a vertex
// left without factors, the capacity used up, the fill grown past `refresh_fill_ratio`, or a
// modification that failed numerically. An Update that converged (no variable's step above the
// threshold) holds a Gauss-Newton fixed point of the whole graph up to the steps left below the
// threshold: on the replays measured (docs/benchmarks.md), within 1e-6 of the batch optimum's
// chi2 at every check (threshold 0.005).
//
// Gauss-Newton meant for a front-end's good initial guesses (the odometry's prediction for a
// new pose), with one safeguard: on data that disagree (wrong loop closures) its steps can run
// away, so a step that more than doubles the objective of the factors it relinearizes (plus
// their residual count) is taken back and halved, up to 8 times (UpdateSummary::shortened_steps;
// Termination::kNoDecrease when that does not help before the step falls below the threshold).
// The step an Update ends on by a budget (iterations, time, callback) is reported in the
// estimate unchecked, as plain Gauss-Newton's. Robust kernels
// (Factor::robust) apply as in Optimize, by iteratively reweighted least squares: a factor's weight
// is its kernel's derivative rho' at its linearization point, so a converged Update is a stationary
// point of the same robust cost. A factor with weight 0 (Tukey's kernel beyond its width) adds
// nothing: a vertex whose every factor has weight 0 makes the system singular.
//
// Not thread-safe; one instance per map.
struct IncrementalOptions {
  // A variable is relinearized when its step's largest tangent coordinate exceeds this
  // (metres / radians for poses). Smaller is closer to the batch optimum and costs more
  // relinearizations.
  double relinearize_threshold = 0.005;
  // When re-eliminating the rows a relinearization changes would cost more than this fraction
  // of a whole factorization's flops (DynamicCholesky::EliminationWork), the system is factorized
  // whole in a fresh order instead, its gauge kept. A large value (1e6): practically never.
  double refactorize_fraction = 0.75;
  // The elimination order is refreshed when the factor's nonzeros per system scalar exceed this
  // many times their value after the last full factorization.
  double refresh_fill_ratio = 1.2;
  // Halve a step that runs away (see the class comment); false: plain Gauss-Newton.
  bool shorten_runaway_steps = true;

  // InvalidArgument unless the threshold is positive, the fraction >= 0 and the ratio >= 1 (all
  // finite); Update checks it.
  Status Validate() const;
};

// One Gauss-Newton iteration of an Update, for the callback.
struct IncrementalIteration {
  int iteration = 0;      // 1, 2, ...
  double max_step = 0.0;  // largest tangent coordinate of the solved step
  // Whose step exceeded the threshold: relinearized before the next iteration, if there is one.
  int relinearized_variables = 0;
  double seconds = 0.0;  // since the Update started
};

// Per-Update limits. An iteration that started finishes; limits are checked between iterations.
struct UpdateBudget {
  int max_iterations = 20;   // Gauss-Newton iterations (solve, then relinearize) at most
  double max_seconds = 0.0;  // wall time; 0: none
  // Called after each iteration; returning false stops the Update (USER_STOP).
  std::function<bool(const IncrementalIteration&)> callback;
};

struct UpdateSummary {
  // kNoDecrease: the solved step ran away (see the class comment) even halved 8 times or down to
  // the relinearization threshold (data that disagree); the map stays at the last
  // linearization points (no step left).
  enum class Termination { kConvergence, kIterationLimit, kTimeLimit, kUserStop, kNoDecrease };
  Termination termination = Termination::kConvergence;
  bool converged() const { return termination == Termination::kConvergence; }
  int iterations = 0;
  int relinearized_variables = 0;  // over all iterations
  int relinearized_factors = 0;    // of the steps taken
  int shortened_steps = 0;         // steps halved because they ran away
  bool refactorized = false;       // at least one full factorization (a new order or a big change)
  int reeliminations = 0;          // relinearizations done by re-eliminating the rows they change
  double max_step = 0.0;           // of the last solve, as shortened (0 after kNoDecrease)
  double seconds = 0.0;            // wall
};
const char* TerminationName(UpdateSummary::Termination termination);

class IncrementalOptimizer {
 public:
  // `registry` describes the accepted variable and factor types; not owned, must outlive this.
  explicit IncrementalOptimizer(const FactorRegistry* registry, IncrementalOptions options = {});
  ~IncrementalOptimizer();
  IncrementalOptimizer(const IncrementalOptimizer&) = delete;
  IncrementalOptimizer& operator=(const IncrementalOptimizer&) = delete;

  // A new vertex and its initial estimate (the linearization point it enters with). Checked as
  // PoseGraph::AddVertex checks it; on failure nothing changes.
  Status AddVertex(VertexId id, std::string_view tag, const double* estimate, bool fixed = false);
  Status AddVertex(Vertex vertex);
  // A new factor between vertices already added, checked as PoseGraph::AddFactor checks it;
  // `key` (may be null) receives the handle RemoveFactor takes. On failure nothing changes.
  Status AddFactor(Factor factor, int64_t* key = nullptr);
  // Whether AddFactor would take `factor` (the same checks; nothing changes).
  Status CheckFactor(const Factor& factor) const;
  // Removes a factor (NotFound for an unknown or already removed key).
  Status RemoveFactor(int64_t key);
  // Removes a vertex no factor uses (FailedPrecondition otherwise; NotFound when absent).
  Status RemoveVertex(VertexId id);

  // Brings the estimate to the optimum of everything added so far, within `budget`. Fails
  // (FailedPrecondition) when the system is not positive definite (a vertex only partly
  // determined, e.g. a pose with a position-only factor alone); the estimate is then the last
  // one reached (the one before the call when the new data itself is singular), and the data
  // added stays: remove what made it singular, then Update again.
  Status Update(const UpdateBudget& budget = {}, UpdateSummary* summary = nullptr);

  // The current estimate of a vertex (ambient_size values of its type): its linearization point
  // moved by the last solved step. NotFound for an unknown id.
  Status Estimate(VertexId id, double* estimate) const;
  // Calls `visit` with every vertex's id and current estimate, in the order the vertices were
  // added (removed ones left out): all estimates without a lookup per id. The estimate pointer
  // is valid only during the call.
  Status VisitEstimates(
      const std::function<void(VertexId id, const double* estimate)>& visit) const;
  // Every vertex and every factor not removed, with the current estimates: a graph to write or
  // to hand to the batch tools.
  Status ExportGraph(PoseGraph* graph) const;
  // chi2 (without kernels) of every factor at the current estimate.
  Status Chi2(double* chi2) const;
  // The a-posteriori variance of unit weight: chi2 over the redundancy (the factors' residuals
  // minus the free scalars of the vertices they use), below 1 where the information is
  // pessimistic (intel's and city10000's files: about 0.02). 1 without redundancy.
  // `redundancy` (may be null) receives the redundancy.
  Status VarianceOfUnitWeight(double* variance, double* redundancy = nullptr) const;
  // The marginal covariance (tangent_size x tangent_size of its type) of a vertex at the last
  // Update's linearization: for poses in covariance.h's world-frame perturbation coordinates
  // (metres, radians; the batch's), for other types in their manifold's tangent. Zero for a
  // vertex held whole (FIX'd or the gauge); FailedPrecondition with changes not yet updated, or
  // for a vertex whose rotation alone is held for the gauge.
  Status MarginalCovariance(VertexId id, Eigen::MatrixXd* covariance) const;
  // The joint marginal covariance of several vertices (distinct, at least one; blocks in the
  // order given, each its type's tangent size), the same conditions. Cost: the factor's columns
  // on the vertices' elimination-tree paths (DynamicCholesky::InverseBlock), not a whole solve.
  Status MarginalCovariance(const std::vector<VertexId>& ids, Eigen::MatrixXd* covariance) const;

  // How far candidate factors (not added) lie from the current map, given the map's
  // uncertainty: distance = r^T (I + J C J^T)^-1 r over their stacked whitened residuals r and
  // Jacobians J at the current estimate, C their vertices' joint marginal covariance (no robust
  // kernels). For a linear model this is the chi2 they would add to the optimum; factors that
  // agree with the map give a chi-square value with their error sizes' sum as degrees of
  // freedom. Judged together, factors must also agree with each other through the map (two loop
  // closures near each other: pairwise consistency). leverage: the largest eigenvalue of
  // J C J^T, how much more uncertain the map is along the factors than they are (above 1 the
  // map knows them less well than they know themselves, and the distance tests little). Zero
  // distance and infinite leverage where the map does not determine what they measure: a vertex
  // without factors (not FIX'd), vertices in different components unless both are anchored (FIX'd
  // vertices or priors), an absolute factor on a component held only by its gauge. The factors are
  // checked as AddFactor checks them (InvalidArgument for none; nothing changes on failure);
  // FailedPrecondition as for MarginalCovariance.
  struct GateResult {
    double distance = 0.0;
    double leverage = 0.0;
  };
  Status GateDistance(const std::vector<Factor>& candidates, GateResult* result) const;

  const FactorRegistry& registry() const;
  int vertex_count() const;
  int factor_count() const;  // not removed
  // Full factorizations so far (first Update, new orders, big relinearizations).
  int refactorizations() const;
  double factor_nonzeros() const;  // of the current L

 private:
  class Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace cairn

#endif  // CAIRN_SOLVERS_INCREMENTAL_OPTIMIZER_H_
