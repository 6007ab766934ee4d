#include "cairn/solvers/online_closure_gate.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <iterator>
#include <limits>
#include <string>
#include <utility>

#include "cairn/core/factor_registry.h"
#include "cairn/solvers/chi_square.h"

namespace cairn {
namespace {

double SecondsSince(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

// A closure's ends, lower id first; a factor of another arity has none (never near).
bool Ends(const Factor& factor, VertexId* low, VertexId* high) {
  if (factor.vertices.size() != 2) return false;
  *low = std::min(factor.vertices[0], factor.vertices[1]);
  *high = std::max(factor.vertices[0], factor.vertices[1]);
  return true;
}

// |a1 - b1| + |a2 - b2|, in doubles (ids are 64-bit and may lie far apart).
double Gap(VertexId a1, VertexId a2, VertexId b1, VertexId b2) {
  return std::abs(static_cast<double>(a1) - static_cast<double>(b1)) +
         std::abs(static_cast<double>(a2) - static_cast<double>(b2));
}

}  // namespace

Status ClosureGateOptions::Validate() const {
  if (!(accept_probability > 0.0 && accept_probability < 1.0))
    return Status::InvalidArgument("accept_probability must be in (0, 1)");
  if (!(reject_scale >= 1.0) || !std::isfinite(reject_scale))
    return Status::InvalidArgument("reject_scale must be >= 1 and finite");
  if (!(max_leverage >= 0.0)) return Status::InvalidArgument("max_leverage must be >= 0");
  if (support_window < 0) return Status::InvalidArgument("support_window must be >= 0");
  if (max_rechecks < 1) return Status::InvalidArgument("max_rechecks must be >= 1");
  if (max_deferred < 0) return Status::InvalidArgument("max_deferred must be >= 0");
  return Status::Ok();
}

const char* ClosureVerdictName(ClosureVerdict verdict) {
  // In the enum's order.
  static constexpr const char* kNames[] = {"pending", "accepted", "deferred", "rejected",
                                           "retracted"};
  const auto index = static_cast<size_t>(verdict);
  return index < std::size(kNames) ? kNames[index] : "unknown";
}

OnlineClosureGate::OnlineClosureGate(IncrementalOptimizer* optimizer, ClosureGateOptions options)
    : optimizer_(optimizer), options_(options) {}

Status OnlineClosureGate::Offer(Factor closure, int64_t* ticket) {
  if (optimizer_ == nullptr) return Status::InvalidArgument("closure gate: no optimizer");
  CAIRN_RETURN_IF_ERROR(options_.Validate());
  CAIRN_RETURN_IF_ERROR(optimizer_->CheckFactor(closure).WithPrefix("offered closure"));
  OfferedClosure offered;
  offered.factor = std::move(closure);
  offered.threshold = ChiSquareQuantile(optimizer_->registry().Find(offered.factor.tag)->error_size,
                                        options_.accept_probability);
  if (ticket != nullptr) *ticket = static_cast<int64_t>(closures_.size());
  pending_.push_back(closures_.size());
  closures_.push_back(std::move(offered));
  return Status::Ok();
}

Status OnlineClosureGate::Retract(int64_t ticket) {
  if (ticket < 0 || ticket >= static_cast<int64_t>(closures_.size()) ||
      closures_[ticket].verdict != ClosureVerdict::kAccepted)
    return Status::NotFound("no accepted closure with ticket " + std::to_string(ticket));
  OfferedClosure& closure = closures_[ticket];
  // NotFound: removed from the optimizer directly; the gate forgets it all the same.
  const Status removed = optimizer_->RemoveFactor(closure.key);
  if (!removed.ok() && removed.code() != Status::Code::kNotFound) return removed;
  closure.verdict = ClosureVerdict::kRetracted;
  closure.key = -1;
  VertexId low, high;
  if (Ends(closure.factor, &low, &high)) {
    const auto [first, last] = accepted_ends_.equal_range(low);
    for (auto it = first; it != last; ++it) {
      if (it->second == high) {
        accepted_ends_.erase(it);
        break;
      }
    }
  }
  return Status::Ok();
}

bool OnlineClosureGate::Near(const Factor& a, const Factor& b) const {
  VertexId a1, a2, b1, b2;
  return Ends(a, &a1, &a2) && Ends(b, &b1, &b2) && Gap(a1, a2, b1, b2) <= options_.support_window;
}

bool OnlineClosureGate::NearAnAccepted(const Factor& closure) const {
  VertexId low, high;
  if (!Ends(closure, &low, &high)) return false;
  const int window = options_.support_window;
  // The accepted closures whose low end lies within the window of this one's, lowest first.
  const VertexId from = low < std::numeric_limits<VertexId>::min() + window
                            ? std::numeric_limits<VertexId>::min()
                            : low - window;
  for (auto it = accepted_ends_.lower_bound(from);
       it != accepted_ends_.end() &&
       static_cast<double>(it->first) - static_cast<double>(low) <= window;
       ++it) {
    if (Gap(low, high, it->first, it->second) <= window) return true;
  }
  return false;
}

Status OnlineClosureGate::EstimateUnitVariance() {
  // Few redundant residuals estimate the variance poorly.
  constexpr double kMinRedundancy = 50.0;
  if (!options_.use_unit_variance) {
    unit_variance_ = 1.0;
    return Status::Ok();
  }
  const int factors = optimizer_->factor_count();
  if (unit_variance_factors_ > 0 && factors < 1.05 * unit_variance_factors_) return Status::Ok();
  double variance = 1.0, redundancy = 0.0;
  CAIRN_RETURN_IF_ERROR(optimizer_->VarianceOfUnitWeight(&variance, &redundancy));
  if (redundancy < kMinRedundancy) return Status::Ok();  // estimated again next Update
  unit_variance_ = std::clamp(variance, 1e-6, 1.0);
  unit_variance_factors_ = factors;
  return Status::Ok();
}

Status OnlineClosureGate::Judge(size_t c, bool recheck, Round* round, ClosureGateSummary* summary) {
  OfferedClosure& closure = closures_[c];
  // A vertex removed since the closure was offered: it can no longer be added.
  if (!optimizer_->CheckFactor(closure.factor).ok()) {
    closure.verdict = ClosureVerdict::kRejected;
    closure.distance = std::numeric_limits<double>::infinity();
    ++summary->rejected;
    return Status::Ok();
  }
  IncrementalOptimizer::GateResult gate;
  const auto start = std::chrono::steady_clock::now();
  const Status gated = optimizer_->GateDistance({closure.factor}, &gate);
  summary->gate_seconds += SecondsSince(start);
  CAIRN_RETURN_IF_ERROR(gated.WithPrefix("closure " + std::to_string(c)));
  closure.distance = gate.distance / unit_variance_;
  closure.leverage = gate.leverage;
  ++closure.judgements;
  ++summary->judged;
  const bool fits = closure.distance <= closure.threshold;
  // Infinite leverage: the map does not relate the closure's vertices, so it cannot judge the
  // closure (the only tie); one such per round, the others judged again once it is in the map.
  const bool unjudgeable = std::isinf(gate.leverage);
  const bool accept = fits && (unjudgeable ? !round->tie
                                           : closure.leverage <= options_.max_leverage ||
                                                 NearAnAccepted(closure.factor));
  if (accept) {
    round->tie = round->tie || unjudgeable;
    round->revived.push_back(recheck);
    round->accepted.push_back(c);
  } else if (closure.distance > options_.reject_scale * closure.threshold ||
             (recheck && closure.judgements > options_.max_rechecks)) {
    closure.verdict = ClosureVerdict::kRejected;
    ++summary->rejected;
  } else {
    closure.verdict = ClosureVerdict::kDeferred;
  }
  return Status::Ok();
}

Status OnlineClosureGate::Support(const std::vector<size_t>& fresh, Round* round,
                                  ClosureGateSummary* summary) {
  const auto chosen = [&](size_t c) {
    return std::find(round->accepted.begin(), round->accepted.end(), c) != round->accepted.end();
  };
  // Deferred, fitting and judgeable at its last judgement (a deferred partner's may be from an
  // older map; the pair is judged at the current one). A tie neither supports nor is supported.
  const auto waiting = [&](size_t c) {
    const OfferedClosure& closure = closures_[c];
    return closure.verdict == ClosureVerdict::kDeferred && closure.distance <= closure.threshold &&
           !std::isinf(closure.leverage) && !chosen(c);
  };
  for (size_t a : fresh) {
    if (!waiting(a)) continue;
    for (size_t b : deferred_) {
      if (b == a || !waiting(b) || !Near(closures_[a].factor, closures_[b].factor)) continue;
      if (!optimizer_->CheckFactor(closures_[b].factor).ok()) {
        closures_[b].verdict = ClosureVerdict::kRejected;  // a vertex removed since
        ++summary->rejected;
        continue;
      }
      IncrementalOptimizer::GateResult gate;
      const auto start = std::chrono::steady_clock::now();
      const Status gated =
          optimizer_->GateDistance({closures_[a].factor, closures_[b].factor}, &gate);
      summary->gate_seconds += SecondsSince(start);
      CAIRN_RETURN_IF_ERROR(
          gated.WithPrefix("closures " + std::to_string(a) + " and " + std::to_string(b)));
      ++summary->pairs;
      if (std::isinf(gate.leverage)) continue;  // the map cannot judge the pair either
      const int dof = optimizer_->registry().Find(closures_[a].factor.tag)->error_size +
                      optimizer_->registry().Find(closures_[b].factor.tag)->error_size;
      if (gate.distance / unit_variance_ > ChiSquareQuantile(dof, options_.accept_probability))
        continue;
      for (size_t c : {a, b}) {
        round->accepted.push_back(c);
        round->revived.push_back(false);
        round->supported.push_back(c);
      }
      break;
    }
  }
  return Status::Ok();
}

Status OnlineClosureGate::Accept(const Round& round, const UpdateBudget& budget,
                                 ClosureGateSummary* summary) {
  for (size_t k = 0; k < round.accepted.size(); ++k) {
    OfferedClosure& closure = closures_[round.accepted[k]];
    CAIRN_RETURN_IF_ERROR(optimizer_->AddFactor(closure.factor, &closure.key));
    closure.verdict = ClosureVerdict::kAccepted;
    closure.revived = round.revived[k];
    closure.supported = std::find(round.supported.begin(), round.supported.end(),
                                  round.accepted[k]) != round.supported.end();
    VertexId low, high;
    if (Ends(closure.factor, &low, &high)) accepted_ends_.emplace(low, high);
    ++summary->accepted;
    if (closure.supported) ++summary->supported;
    if (closure.revived) ++summary->revived;
  }
  return OptimizerUpdate(budget, summary);
}

Status OnlineClosureGate::OptimizerUpdate(const UpdateBudget& budget, ClosureGateSummary* summary) {
  ++summary->optimizer_updates;
  CAIRN_RETURN_IF_ERROR(optimizer_->Update(budget, &summary->last_update));
  summary->iterations += summary->last_update.iterations;
  summary->converged = summary->converged && summary->last_update.converged();
  return Status::Ok();
}

void OnlineClosureGate::Tidy(const std::vector<size_t>& fresh) {
  // Fresh closures not decided (those a failure left between judgement and Accept) wait again.
  std::vector<size_t> undecided;
  for (size_t c : fresh) {
    if (closures_[c].verdict == ClosureVerdict::kPending) undecided.push_back(c);
  }
  pending_.insert(pending_.begin(), undecided.begin(), undecided.end());
  deferred_.erase(
      std::remove_if(deferred_.begin(), deferred_.end(),
                     [&](size_t c) { return closures_[c].verdict != ClosureVerdict::kDeferred; }),
      deferred_.end());
}

Status OnlineClosureGate::Update(const UpdateBudget& budget, ClosureGateSummary* summary_out) {
  const auto start = std::chrono::steady_clock::now();
  ClosureGateSummary local;
  ClosureGateSummary& summary = summary_out != nullptr ? *summary_out : local;
  summary = ClosureGateSummary();
  if (optimizer_ == nullptr) return Status::InvalidArgument("closure gate: no optimizer");
  CAIRN_RETURN_IF_ERROR(options_.Validate());
  // The caller's callback, watched: once it asked to stop (even on an iteration that
  // converged), nothing more is judged or updated in this call.
  UpdateBudget watched = budget;
  stopped_ = false;
  if (budget.callback) {
    watched.callback = [this, &budget](const IncrementalIteration& iteration) {
      if (stopped_ || !budget.callback(iteration)) stopped_ = true;
      return !stopped_;
    };
  }
  CAIRN_RETURN_IF_ERROR(OptimizerUpdate(watched, &summary));
  // Stopped by the caller: the closures are judged at the next Update.
  if (stopped_) {
    summary.deferred = static_cast<int>(deferred_.size());
    summary.seconds = SecondsSince(start);
    return Status::Ok();
  }
  CAIRN_RETURN_IF_ERROR(EstimateUnitVariance());
  summary.unit_variance = unit_variance_;

  std::vector<size_t> fresh;
  fresh.swap(pending_);
  const Status status = JudgeAndAccept(fresh, watched, &summary);
  Tidy(fresh);
  if (!status.ok()) return status;
  while (deferred_.size() > static_cast<size_t>(options_.max_deferred)) {
    closures_[deferred_.front()].verdict = ClosureVerdict::kRejected;
    ++summary.rejected;
    deferred_.erase(deferred_.begin());
  }
  summary.deferred = static_cast<int>(deferred_.size());
  summary.seconds = SecondsSince(start);
  return Status::Ok();
}

Status OnlineClosureGate::JudgeAndAccept(const std::vector<size_t>& fresh,
                                         const UpdateBudget& budget, ClosureGateSummary* summary) {
  // The new closures, each alone at the map of the trusted data, then with support.
  Round round;
  for (size_t c : fresh) {
    CAIRN_RETURN_IF_ERROR(Judge(c, /*recheck=*/false, &round, summary));
    if (closures_[c].verdict == ClosureVerdict::kDeferred) deferred_.push_back(c);
  }
  CAIRN_RETURN_IF_ERROR(Support(fresh, &round, summary));
  if (round.accepted.empty()) return Status::Ok();
  CAIRN_RETURN_IF_ERROR(Accept(round, budget, summary));
  if (stopped_) return Status::Ok();
  // The map moved: the deferred closures judged again, the revived ones added.
  Round again;
  for (size_t c : deferred_) {
    if (closures_[c].verdict == ClosureVerdict::kDeferred)
      CAIRN_RETURN_IF_ERROR(Judge(c, /*recheck=*/true, &again, summary));
  }
  if (again.accepted.empty()) return Status::Ok();
  return Accept(again, budget, summary);
}

}  // namespace cairn
