#ifndef CAIRN_SOLVERS_SRC_INCREMENTAL_STATE_H_
#define CAIRN_SOLVERS_SRC_INCREMENTAL_STATE_H_

#include <array>
#include <chrono>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include <ceres/cost_function.h>
#include <ceres/loss_function.h>
#include <ceres/manifold.h>
#include <Eigen/Core>

#include "cairn/core/factor.h"
#include "cairn/core/factor_registry.h"
#include "cairn/core/pose_graph.h"
#include "cairn/core/status.h"
#include "cairn/solvers/dynamic_cholesky.h"
#include "cairn/solvers/incremental_optimizer.h"
#include "factor_linearization.h"

namespace cairn::internal {

// The state behind IncrementalOptimizer: the vertices (with their linearization points), the
// factors (with their Jacobians at the points they were linearized at, for downdates) and the
// factorized normal equations. incremental_optimizer.cc keeps the data, incremental_system.cc
// the linear system, incremental_update.cc its Gauss-Newton update, incremental_marginals.cc the
// marginals and gate distances.
using Point = std::array<double, kMaxVertexAmbientSize>;  // a vertex's ambient coordinates
using GateResult = IncrementalOptimizer::GateResult;

struct IncrementalVariable {
  Point point{};                              // linearization point (ambient)
  const ceres::Manifold* manifold = nullptr;  // in the system (may hold a gauge rotation)
  int offset = -1;    // first scalar in the system's elimination order; -1: not in the system
  int tangent = 0;    // its scalars in the system
  bool held = false;  // held whole (FIX'd or the gauge): never in the system
  bool rotation_held = false;
  std::vector<int> factors;  // alive factor slots that use it
};

struct IncrementalFactor {
  Factor factor;
  const FactorType* type = nullptr;
  std::unique_ptr<ceres::CostFunction> cost;
  std::unique_ptr<ceres::LossFunction> loss;  // its robust kernel's; null without one
  std::vector<int> variables;                 // vertex indices, in the factor's order
  bool alive = true;
  bool in_system = false;             // its J^T J and J^T r are in the system
  FactorLinearization linearization;  // at the points it was last linearized at
};

// Per connected component (the root of a union-find over vertex indices): what decides whether
// new data changes the gauge, which only a full refresh (ChooseGauge) may do.
struct ComponentInfo {
  bool in_system = false;  // a component of the last refresh (has factors)
  bool stable = false;     // FIX'd or anchored by priors: new vertices and priors keep its gauge
  bool has_fixed = false;
  VertexId gauge_id = 0;     // its held gauge vertex (when not stable)
  bool gauge_holds = false;  // that vertex's type holds_gauge
  // Over vertices not yet in the system (fresh ones) merged into it:
  bool any_holds = false;
  VertexId min_holds_id = 0;
};

class IncrementalState {
 public:
  IncrementalState(const FactorRegistry* registry, const IncrementalOptions& options);

  // The data (incremental_optimizer.cc).
  Status AddVertex(Vertex vertex);
  Status AddFactor(Factor factor, int64_t* key);
  Status RemoveFactor(int64_t key);
  Status RemoveVertex(VertexId id);
  Status Estimate(int index, double* estimate) const;
  Status Chi2(double* chi2) const;
  Status VarianceOfUnitWeight(double* variance, double* redundancy) const;
  Status ExportGraph(PoseGraph* graph) const;
  // The marginals (incremental_marginals.cc): see IncrementalOptimizer's.
  Status MarginalCovariance(const std::vector<VertexId>& ids, Eigen::MatrixXd* covariance) const;
  Status GateDistance(const std::vector<Factor>& candidates, GateResult* result) const;
  Status CheckFactor(const Factor& candidate) const;  // AddFactor's checks

  // The Gauss-Newton update (incremental_update.cc) on the system (incremental_system.cc).
  Status Update(const UpdateBudget& budget, UpdateSummary* summary);

  const PoseGraph& vertices() const { return graph_; }
  int alive_factors() const { return alive_factors_; }
  int refactorizations() const { return refactorizations_; }
  double factor_nonzeros() const { return cholesky_.factor_nonzeros(); }

 private:
  // A full factorization at the current estimate in a fresh order, with the gauge chosen anew.
  Status Refresh();
  // The same with the gauge and the components kept: the variables `in_system` (by index), the
  // linearization points moved to `estimates` (CurrentEstimates').
  Status Refactorize(const std::vector<char>& in_system, const std::vector<Point>& estimates);
  // Every variable's estimate: its point moved by its step (on its manifold).
  Status CurrentEstimates(std::vector<Point>* estimates) const;
  // Whether the pending changes keep the gauge and fit the capacity (else: Refresh).
  bool PendingFitsIncrementally();
  // Whether each removed factor's vertices are all in one pending factor (a factor replaced by a
  // new one, as the hierarchy's recomputed coarse factors are): then no component can split, and
  // PendingFitsIncrementally need not count them over every factor.
  bool RemovalsAreReplaced() const;
  // Applies pending factors, new vertices and removals as modifications of the factorization.
  Status ApplyPending();
  // Moves the variables' linearization points by their solved steps and replaces their factors'
  // terms: by a downdate and an update (few rows), by re-eliminating the rows they change (the
  // elimination-tree ancestors of their variables; DynamicCholesky::RefactorizeRows), or, when that
  // would cost more than refactorize_fraction of the factor's work, by Refactorize. `*factors`: how
  // many were relinearized (0 after Refactorize).
  // `*moved` false when the step ran away (StepBounded): taken back, the points, the system and
  // the solved step are as they were.
  Status Relinearize(const std::vector<int>& variables, int* factors, bool* moved);
  // Relinearize by Refactorize at every variable's estimate, `slots` the relinearized factors
  // with their objective `before` and `slot_residuals` at the old points; taken back the same way.
  Status RefactorizeAtEstimates(const std::vector<int>& slots, double before, int slot_residuals,
                                bool* moved);
  // A factor's term of the gradient replaced by that of a new linearization at its variables'
  // points (the factorization untouched).
  Status RelinearizeSlot(int slot);
  // `modify` (a change of the factorization); when it fails numerically (FailedPrecondition, a
  // downdate that lost definiteness to rounding) without having refactorized, one Refresh
  // instead. On failure the next Update refreshes.
  Status ModifyOrRefresh(const std::function<Status()>& modify);
  // One Gauss-Newton step: relinearizes the variables `*over` the threshold, halving the step
  // while it runs away (StepBounded). kNoDecrease: still running away after kMaxStepHalvings
  // halvings or with nothing left over the threshold; kOutOfTime: `max_seconds` (> 0) since
  // `start` passed while halving. `*over` and summary->max_step follow the halvings.
  enum class StepOutcome { kMoved, kNoDecrease, kOutOfTime };
  Status TakeStep(std::chrono::steady_clock::time_point start, double max_seconds,
                  std::vector<int>* over, UpdateSummary* summary, StepOutcome* outcome);
  // The objective of the factors in `slots` (those in the system) at their linearization points,
  // and their residual count.
  double SlotObjective(const std::vector<int>& slots, int* residuals) const;
  // Whether factors whose objective went from `before` to `after` stay within
  // kMaxObjectiveGrowth times it plus their residual count (always, without the guard).
  bool StepBounded(double before, double after, int residuals) const;
  // A's upper triangle (the free slots the identity's), from the factors' stored
  // linearizations.
  void UpperTriangle(SparseColumns* upper) const;
  Status Solve();
  Status LinearizeSlot(int slot);
  // The system scalars of a factor's variables in the system, in its Jacobian's column order.
  void SystemScalarsOf(const IncrementalFactor& factor, std::vector<int>* scalars) const;
  // b -= sign * J^T r of a factor's stored linearization.
  void AccumulateGradient(const IncrementalFactor& factor, double sign);
  // sign * J^T J of a factor's stored linearization: its upper triangle's entries in system
  // scalars.
  struct GramEntry {
    int row, column;
    double value;
  };
  void AppendGram(const IncrementalFactor& factor, double sign, std::vector<GramEntry>* entries);
  // The entries' upper triangle as capacity_ columns (repeats summed).
  void ColumnsOf(const std::vector<GramEntry>& entries, SparseColumns* upper) const;
  // C's columns (one per residual row) for J restricted to scalars below `limit`.
  void AppendColumns(const IncrementalFactor& factor, int limit, SparseColumns* c) const;
  double MaxStep(std::vector<int>* over_threshold) const;
  int Find(int index);
  int ComponentOf(int index) const;  // Find without path compression
  // FailedPrecondition unless the factorization holds every change (`what` names the caller).
  Status CheckFactorized(const std::string& what) const;
  // Whether the map determines what the candidates (their vertices `indices`) measure.
  bool MapRelates(const std::vector<Factor>& candidates, const std::vector<int>& indices) const;
  // The joint covariance of the system scalars of vertices (indices, distinct), in their
  // system tangents (none for held ones).
  Status SystemCovariance(const std::vector<int>& indices, Eigen::MatrixXd* covariance) const;
  void ResetComponents();

  const FactorRegistry* registry_;
  IncrementalOptions options_;
  PoseGraph graph_;  // the vertices (as added) and the validation of factors
  std::vector<IncrementalVariable> variables_;  // parallel to graph_.vertices()
  std::vector<IncrementalFactor> factors_;      // by key; removed ones stay, not alive
  int alive_factors_ = 0;
  std::vector<int> pending_factors_;  // added since the last Update
  std::vector<int> removed_factors_;  // removed since the last Update while in the system
  bool needs_refresh_ = true;

  std::vector<int> parent_;                // union-find over vertex indices
  std::vector<ComponentInfo> components_;  // by root
  int system_components_ = 0;              // components with factors at the last refresh

  DynamicCholesky cholesky_;
  int used_ = 0;      // scalars in use
  int capacity_ = 0;  // scalars of the factorization (the rest are free identity slots)
  std::vector<int> variable_at_scalar_;  // by system scalar: the variable starting there, or -1
  double nonzeros_per_scalar_ = 0.0;     // after the last full factorization
  Eigen::VectorXd gradient_;             // b = -J^T r, by system scalar
  Eigen::VectorXd delta_;                // the last solved step, by system scalar
  int refactorizations_ = 0;
  int reeliminations_ = 0;            // relinearizations by RefactorizeRows
  FactorVertices linearize_scratch_;  // LinearizeSlot's
  std::vector<int> scalars_scratch_;  // AppendGram's

  // Hold a pose's rotation for the gauge (GraphProblem's choice).
  ceres::SubsetManifold se2_rotation_held_{3, {2}};
  ceres::SubsetManifold se3_rotation_held_{7, {3, 4, 5, 6}};
};

}  // namespace cairn::internal

#endif  // CAIRN_SOLVERS_SRC_INCREMENTAL_STATE_H_
