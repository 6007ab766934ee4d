// The Gauss-Newton update of IncrementalOptimizer on its linear system (incremental_system.cc):
// solve, move the variables whose step passes the relinearization threshold and replace their
// factors' terms, taking back and halving a step that runs away, until no step passes it or the
// budget ends. Conventions as in incremental_system.cc.

#include <algorithm>
#include <chrono>
#include <cmath>
#include <functional>
#include <numeric>
#include <vector>

#include "incremental_state.h"

namespace cairn::internal {

namespace {

using Clock = std::chrono::steady_clock;

// Relinearized factors with at most this many residual rows in all are downdated and updated in
// the factorization (a pass per 8 rows along their elimination-tree paths); more re-eliminate
// the rows they change. Measured on city10000 (cairn_bench_online, refactorize_fraction 0.7-0.85,
// before the kernel's restrict loop, one process): 32 rows 7.0 ms per step, 128 6.1, 512 7.5.
constexpr int kMaxModifiedRows = 128;

// A step is taken back when the objective of the factors it relinearizes, at their new points,
// exceeds this many times its value at the old ones plus their residual count (about what
// consistent factors add at an optimum): a guard against Gauss-Newton steps that run away on
// data that disagree, loose enough that consistent data never meets it (a subset's objective can
// rise while the whole graph's falls, so a strict decrease would refuse good steps).
constexpr double kMaxObjectiveGrowth = 2.0;
// A refused step is halved at most this many times before the update stops (kNoDecrease).
constexpr int kMaxStepHalvings = 8;

double SecondsSince(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

}  // namespace

double IncrementalState::SlotObjective(const std::vector<int>& slots, int* residuals) const {
  double objective = 0.0;
  if (residuals != nullptr) *residuals = 0;
  for (int slot : slots) {
    const IncrementalFactor& factor = factors_[slot];
    if (!factor.alive || !factor.in_system) continue;
    objective += factor.linearization.objective;
    if (residuals != nullptr) *residuals += factor.type->error_size;
  }
  return objective;
}

bool IncrementalState::StepBounded(double before, double after, int residuals) const {
  return !options_.shorten_runaway_steps || after <= kMaxObjectiveGrowth * before + residuals;
}

Status IncrementalState::RefactorizeAtEstimates(const std::vector<int>& slots, double before,
                                                int slot_residuals, bool* moved) {
  std::vector<char> in_system(variables_.size());
  for (size_t v = 0; v < variables_.size(); ++v) in_system[v] = variables_[v].offset >= 0;
  // Made anew, the factor moves every variable to its estimate (the others than the
  // relinearized ones by less than the threshold); taken back by making it anew at the old
  // points with each variable's step as it was (the new order moves the steps' offsets).
  std::vector<Point> estimates, old_points(variables_.size());
  std::vector<Eigen::VectorXd> old_steps(variables_.size());
  for (size_t v = 0; v < variables_.size(); ++v) {
    const IncrementalVariable& variable = variables_[v];
    old_points[v] = variable.point;
    if (variable.offset >= 0) old_steps[v] = delta_.segment(variable.offset, variable.tangent);
  }
  CAIRN_RETURN_IF_ERROR(CurrentEstimates(&estimates));
  CAIRN_RETURN_IF_ERROR(Refactorize(in_system, estimates));  // the gauge and components kept
  *moved = StepBounded(before, SlotObjective(slots, nullptr), slot_residuals);
  if (*moved) return Status::Ok();
  CAIRN_RETURN_IF_ERROR(Refactorize(in_system, old_points));
  for (size_t v = 0; v < variables_.size(); ++v) {
    const IncrementalVariable& variable = variables_[v];
    if (variable.offset >= 0 && old_steps[v].size() == variable.tangent)
      delta_.segment(variable.offset, variable.tangent) = old_steps[v];
  }
  return Status::Ok();
}

Status IncrementalState::Relinearize(const std::vector<int>& variables, int* factor_count,
                                     bool* moved) {
  *factor_count = 0;
  *moved = false;
  // The relinearized variables' factors change A's values (not its pattern) in the rows and
  // columns of their variables: the factor's rows there and above them in the elimination tree
  // change.
  std::vector<int> slots;
  for (int v : variables) {
    for (int slot : variables_[v].factors) slots.push_back(slot);
  }
  std::sort(slots.begin(), slots.end());
  slots.erase(std::unique(slots.begin(), slots.end()), slots.end());
  // A Gauss-Newton step on data that disagree can raise the objective, and such steps can grow
  // without bound: the step is taken back when it leaves these variables' factors unbounded
  // (StepBounded; their objective at the new points against the old) and the caller shortens it.
  int slot_residuals = 0;
  const double before = SlotObjective(slots, &slot_residuals);
  // Few factors: a downdate at the old linearization and an update at the new one cost a few
  // passes along their elimination-tree paths; more: re-eliminate the rows they change.
  int residuals = 0;
  for (int slot : slots) {
    if (factors_[slot].in_system) residuals += factors_[slot].type->error_size;
  }
  const bool modify = residuals <= kMaxModifiedRows;
  std::vector<int> rows;
  if (!modify) {
    std::vector<int> changed;  // the scalars of the relinearized factors' variables
    std::vector<int> scalars_of;
    for (int slot : slots) {
      if (!factors_[slot].in_system) continue;
      SystemScalarsOf(factors_[slot], &scalars_of);
      changed.insert(changed.end(), scalars_of.begin(), scalars_of.end());
    }
    // Re-eliminating much of the factor costs more than factorizing it whole in a fresh order,
    // which has less fill.
    rows = cholesky_.RowsAffectedBy(changed);
    if (cholesky_.EliminationWork(&rows) >
        options_.refactorize_fraction * cholesky_.EliminationWork(nullptr)) {
      return RefactorizeAtEstimates(slots, before, slot_residuals, moved);
    }
  }
  std::vector<Point> old_points(variables.size());
  std::vector<Eigen::VectorXd> old_steps(variables.size());
  for (size_t k = 0; k < variables.size(); ++k) {
    IncrementalVariable& variable = variables_[variables[k]];
    old_points[k] = variable.point;
    old_steps[k] = delta_.segment(variable.offset, variable.tangent);
    Point moved_to{};
    CAIRN_RETURN_IF_ERROR(Estimate(variables[k], moved_to.data()));
    variable.point = moved_to;
    delta_.segment(variable.offset, variable.tangent).setZero();
  }
  SparseColumns old_columns, new_columns;
  std::vector<GramEntry> change;  // of A, when re-eliminating: new J^T J - old J^T J
  for (int slot : slots) {
    IncrementalFactor& factor = factors_[slot];
    if (!factor.in_system) continue;
    if (modify) {
      AppendColumns(factor, used_, &old_columns);
    } else {
      AppendGram(factor, -1.0, &change);
    }
    CAIRN_RETURN_IF_ERROR(RelinearizeSlot(slot));
    if (modify) {
      AppendColumns(factor, used_, &new_columns);
    } else {
      AppendGram(factor, 1.0, &change);
    }
  }
  *moved = StepBounded(before, SlotObjective(slots, nullptr), slot_residuals);
  if (!*moved) {  // back to the old points and their linearization; the factor is untouched
    for (size_t k = 0; k < variables.size(); ++k) {
      IncrementalVariable& variable = variables_[variables[k]];
      variable.point = old_points[k];
      delta_.segment(variable.offset, variable.tangent) = old_steps[k];
    }
    for (int slot : slots) {
      if (factors_[slot].in_system) CAIRN_RETURN_IF_ERROR(RelinearizeSlot(slot));
    }
    return Status::Ok();
  }
  *factor_count = static_cast<int>(slots.size());
  if (modify) {
    old_columns.Finish();
    new_columns.Finish();
    CAIRN_RETURN_IF_ERROR(cholesky_.Modify(true, new_columns));
    return cholesky_.Modify(false, old_columns);
  }
  SparseColumns upper;
  ColumnsOf(change, &upper);
  CAIRN_RETURN_IF_ERROR(cholesky_.RefactorizeRows(rows, upper));
  ++reeliminations_;
  return Status::Ok();
}

void IncrementalState::ColumnsOf(const std::vector<GramEntry>& entries,
                                 SparseColumns* upper) const {
  // A counting sort by column; Finish sorts each column's rows and sums repeats.
  upper->column_starts.assign(capacity_ + 1, 0);
  for (const GramEntry& entry : entries) ++upper->column_starts[entry.column + 1];
  std::partial_sum(upper->column_starts.begin(), upper->column_starts.end(),
                   upper->column_starts.begin());
  upper->rows.resize(entries.size());
  upper->values.resize(entries.size());
  std::vector<int> next(upper->column_starts.begin(), upper->column_starts.end() - 1);
  for (const GramEntry& entry : entries) {
    upper->rows[next[entry.column]] = entry.row;
    upper->values[next[entry.column]++] = entry.value;
  }
  upper->Finish();
}

void IncrementalState::AppendGram(const IncrementalFactor& factor, double sign,
                                  std::vector<GramEntry>* entries) {
  std::vector<int>& scalars = scalars_scratch_;
  SystemScalarsOf(factor, &scalars);
  const RowMajorMatrix& jacobian = factor.linearization.jacobian;
  for (size_t a = 0; a < scalars.size(); ++a) {
    for (size_t b = 0; b < scalars.size(); ++b) {
      if (scalars[a] > scalars[b]) continue;
      entries->push_back({scalars[a], scalars[b], sign * jacobian.col(a).dot(jacobian.col(b))});
    }
  }
}

Status IncrementalState::RelinearizeSlot(int slot) {
  const IncrementalFactor& factor = factors_[slot];
  AccumulateGradient(factor, -1.0);
  CAIRN_RETURN_IF_ERROR(LinearizeSlot(slot));
  AccumulateGradient(factor, 1.0);
  return Status::Ok();
}

Status IncrementalState::Solve() {
  Eigen::MatrixXd solution;
  CAIRN_RETURN_IF_ERROR(cholesky_.Solve(gradient_, &solution));
  if (!solution.allFinite()) return Status::Internal("the solved step is not finite");
  delta_ = solution.col(0);
  return Status::Ok();
}

double IncrementalState::MaxStep(std::vector<int>* over_threshold) const {
  over_threshold->clear();
  double max_step = 0.0;
  for (size_t v = 0; v < variables_.size(); ++v) {
    const IncrementalVariable& variable = variables_[v];
    if (variable.offset < 0) continue;
    const double step = delta_.segment(variable.offset, variable.tangent).lpNorm<Eigen::Infinity>();
    max_step = std::max(max_step, step);
    if (step > options_.relinearize_threshold) over_threshold->push_back(static_cast<int>(v));
  }
  return max_step;
}

Status IncrementalState::ModifyOrRefresh(const std::function<Status()>& modify) {
  const int refactorizations = refactorizations_;
  Status status = modify();
  if (!status.ok() && status.code() == Status::Code::kFailedPrecondition &&
      refactorizations_ == refactorizations) {
    status = Refresh();
  }
  if (!status.ok()) needs_refresh_ = true;
  return status;
}

Status IncrementalState::TakeStep(std::chrono::steady_clock::time_point start, double max_seconds,
                                  std::vector<int>* over, UpdateSummary* summary,
                                  StepOutcome* outcome) {
  // A step that would run away (StepBounded) is halved until it does not, or until what is left
  // of it is below the relinearization threshold everywhere.
  for (int halving = 0;; ++halving) {
    bool moved = false;
    bool failed = false;  // and refreshed instead, which moved every variable
    CAIRN_RETURN_IF_ERROR(ModifyOrRefresh([&] {
      int factors = 0;
      Status status = Relinearize(*over, &factors, &moved);
      summary->relinearized_factors += factors;
      failed = !status.ok();
      return status;
    }));
    if (moved || failed) {
      *outcome = StepOutcome::kMoved;
      return Status::Ok();
    }
    ++summary->shortened_steps;
    delta_ *= 0.5;
    summary->max_step = MaxStep(over);
    if (over->empty() || halving + 1 >= kMaxStepHalvings) {
      *outcome = StepOutcome::kNoDecrease;
      return Status::Ok();
    }
    if (max_seconds > 0.0 && SecondsSince(start) >= max_seconds) {
      *outcome = StepOutcome::kOutOfTime;
      return Status::Ok();
    }
  }
}

Status IncrementalState::Update(const UpdateBudget& budget, UpdateSummary* summary) {
  const Clock::time_point start = Clock::now();
  *summary = UpdateSummary{};
  if (budget.max_iterations < 1)
    return Status::InvalidArgument("Update: max_iterations must be at least 1");
  if (!(budget.max_seconds >= 0.0) || !std::isfinite(budget.max_seconds))
    return Status::InvalidArgument("Update: max_seconds must be 0 (none) or positive");
  CAIRN_RETURN_IF_ERROR(options_.Validate().WithPrefix("Update"));
  const int refactorizations_before = refactorizations_;
  const int reeliminations_before = reeliminations_;
  // A modification that fails numerically (a downdate that lost definiteness to rounding) is
  // retried as one full factorization; what still fails then is the data's.
  CAIRN_RETURN_IF_ERROR(
      ModifyOrRefresh([&] { return PendingFitsIncrementally() ? ApplyPending() : Refresh(); }));
  using Termination = UpdateSummary::Termination;
  std::vector<int> over;
  for (int iteration = 1;; ++iteration) {
    if (Status status = Solve(); !status.ok()) {
      needs_refresh_ = true;
      return status;
    }
    summary->iterations = iteration;
    summary->max_step = MaxStep(&over);
    IncrementalIteration info;
    info.iteration = iteration;
    info.max_step = summary->max_step;
    info.relinearized_variables = static_cast<int>(over.size());
    info.seconds = SecondsSince(start);
    const bool go_on = !budget.callback || budget.callback(info);
    if (over.empty()) {
      summary->termination = Termination::kConvergence;
      break;
    }
    if (!go_on) {
      summary->termination = Termination::kUserStop;
      break;
    }
    if (iteration >= budget.max_iterations) {
      summary->termination = Termination::kIterationLimit;
      break;
    }
    if (budget.max_seconds > 0.0 && info.seconds >= budget.max_seconds) {
      summary->termination = Termination::kTimeLimit;
      break;
    }
    StepOutcome outcome = StepOutcome::kMoved;
    CAIRN_RETURN_IF_ERROR(TakeStep(start, budget.max_seconds, &over, summary, &outcome));
    if (outcome == StepOutcome::kOutOfTime) {  // the shortened step stays unchecked, as at any
      summary->termination = Termination::kTimeLimit;  // budget stop
      break;
    }
    if (outcome == StepOutcome::kNoDecrease) {  // the map stays at the last points taken
      delta_.setZero();
      summary->max_step = 0.0;
      summary->termination = Termination::kNoDecrease;
      break;
    }
    summary->relinearized_variables += static_cast<int>(over.size());
  }
  summary->refactorized = refactorizations_ > refactorizations_before;
  summary->reeliminations = reeliminations_ - reeliminations_before;
  summary->seconds = SecondsSince(start);
  return Status::Ok();
}

}  // namespace cairn::internal
