#include "cairn/solvers/online_closure_gate.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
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

}  // namespace

Status ClosureGateOptions::Validate() const {
  if (!(accept_probability > 0.0 && accept_probability < 1.0))
    return Status::InvalidArgument("accept_probability must be in (0, 1)");
  if (!(reject_scale >= 1.0) || !std::isfinite(reject_scale))
    return Status::InvalidArgument("reject_scale must be >= 1 and finite");
  if (!(max_leverage >= 0.0) || std::isnan(max_leverage))
    return Status::InvalidArgument("max_leverage must be >= 0");
  if (support_window < 0) return Status::InvalidArgument("support_window must be >= 0");
  if (max_rechecks < 1) return Status::InvalidArgument("max_rechecks must be >= 1");
  if (max_deferred < 0) return Status::InvalidArgument("max_deferred must be >= 0");
  return Status::Ok();
}

const char* ClosureVerdictName(ClosureVerdict verdict) {
  switch (verdict) {
    case ClosureVerdict::kPending:
      return "pending";
    case ClosureVerdict::kAccepted:
      return "accepted";
    case ClosureVerdict::kDeferred:
      return "deferred";
    case ClosureVerdict::kRejected:
      return "rejected";
  }
  return "unknown";
}

OnlineClosureGate::OnlineClosureGate(IncrementalOptimizer* optimizer, ClosureGateOptions options)
    : optimizer_(optimizer), options_(options) {}

Status OnlineClosureGate::Offer(Factor closure, int64_t* ticket) {
  if (optimizer_ == nullptr) return Status::InvalidArgument("closure gate: no optimizer");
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

namespace {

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

bool OnlineClosureGate::Near(const Factor& a, const Factor& b) const {
  VertexId a1, a2, b1, b2;
  return Ends(a, &a1, &a2) && Ends(b, &b1, &b2) && Gap(a1, a2, b1, b2) <= options_.support_window;
}

bool OnlineClosureGate::NearAnAccepted(const Factor& closure) const {
  VertexId low, high;
  if (!Ends(closure, &low, &high)) return false;
  const double window = options_.support_window;
  // The accepted closures whose low end lies within the window of this one's, lowest first.
  const VertexId from =
      static_cast<double>(low) - window < static_cast<double>(std::numeric_limits<VertexId>::min())
          ? std::numeric_limits<VertexId>::min()
          : low - options_.support_window;
  for (auto it = accepted_ends_.lower_bound(from);
       it != accepted_ends_.end() && static_cast<double>(it->first) <= low + window; ++it) {
    if (Gap(low, high, it->first, it->second) <= window) return true;
  }
  return false;
}

Status OnlineClosureGate::EstimateUnitVariance() {
  // Few redundant residuals estimate the variance poorly.
  constexpr double kMinRedundancy = 50.0;
  const int factors = optimizer_->factor_count();
  if (!options_.use_unit_variance) {
    unit_variance_ = 1.0;
    return Status::Ok();
  }
  if (unit_variance_factors_ > 0 && factors < 1.05 * unit_variance_factors_) return Status::Ok();
  double variance = 1.0, redundancy = 0.0;
  CAIRN_RETURN_IF_ERROR(optimizer_->VarianceOfUnitWeight(&variance, &redundancy));
  if (redundancy < kMinRedundancy) return Status::Ok();  // estimated again next Update
  unit_variance_ = std::clamp(variance, 1e-6, 1.0);
  unit_variance_factors_ = factors;
  return Status::Ok();
}

Status OnlineClosureGate::Judge(size_t c, bool recheck, std::vector<size_t>* accepted,
                                ClosureGateSummary* summary) {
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
  // An infinite leverage: nothing else relates the vertices (the only tie).
  if (fits && (closure.leverage <= options_.max_leverage || std::isinf(gate.leverage) ||
               NearAnAccepted(closure.factor))) {
    closure.revived = recheck;
    accepted->push_back(c);
  } else if (closure.distance > options_.reject_scale * closure.threshold ||
             (recheck && closure.judgements > options_.max_rechecks)) {
    closure.verdict = ClosureVerdict::kRejected;
    ++summary->rejected;
  } else {
    closure.verdict = ClosureVerdict::kDeferred;
  }
  return Status::Ok();
}

Status OnlineClosureGate::Support(const std::vector<size_t>& fresh, std::vector<size_t>* accepted,
                                  ClosureGateSummary* summary) {
  const auto waiting = [&](size_t c) {
    const OfferedClosure& closure = closures_[c];
    return closure.verdict == ClosureVerdict::kDeferred && closure.distance <= closure.threshold &&
           std::find(accepted->begin(), accepted->end(), c) == accepted->end();
  };
  for (size_t a : fresh) {
    if (!waiting(a)) continue;
    for (size_t b : deferred_) {
      if (b == a || !waiting(b) || !Near(closures_[a].factor, closures_[b].factor)) continue;
      IncrementalOptimizer::GateResult gate;
      const auto start = std::chrono::steady_clock::now();
      const Status gated =
          optimizer_->GateDistance({closures_[a].factor, closures_[b].factor}, &gate);
      summary->gate_seconds += SecondsSince(start);
      CAIRN_RETURN_IF_ERROR(
          gated.WithPrefix("closures " + std::to_string(a) + " and " + std::to_string(b)));
      ++summary->pairs;
      const int dof = optimizer_->registry().Find(closures_[a].factor.tag)->error_size +
                      optimizer_->registry().Find(closures_[b].factor.tag)->error_size;
      if (gate.distance / unit_variance_ > ChiSquareQuantile(dof, options_.accept_probability))
        continue;
      for (size_t c : {a, b}) {
        closures_[c].supported = true;
        accepted->push_back(c);
      }
      break;
    }
  }
  return Status::Ok();
}

Status OnlineClosureGate::Accept(const std::vector<size_t>& accepted, const UpdateBudget& budget,
                                 ClosureGateSummary* summary) {
  for (size_t c : accepted) {
    OfferedClosure& closure = closures_[c];
    CAIRN_RETURN_IF_ERROR(optimizer_->AddFactor(closure.factor, &closure.key));
    closure.verdict = ClosureVerdict::kAccepted;
    VertexId low, high;
    if (Ends(closure.factor, &low, &high)) accepted_ends_.emplace(low, high);
    ++summary->accepted;
    if (closure.supported) ++summary->supported;
    if (closure.revived) ++summary->revived;
  }
  deferred_.erase(
      std::remove_if(deferred_.begin(), deferred_.end(),
                     [&](size_t c) { return closures_[c].verdict != ClosureVerdict::kDeferred; }),
      deferred_.end());
  ++summary->optimizer_updates;
  return optimizer_->Update(budget, &summary->last_update);
}

Status OnlineClosureGate::Update(const UpdateBudget& budget, ClosureGateSummary* summary_out) {
  const auto start = std::chrono::steady_clock::now();
  ClosureGateSummary local;
  ClosureGateSummary& summary = summary_out != nullptr ? *summary_out : local;
  summary = ClosureGateSummary();
  if (optimizer_ == nullptr) return Status::InvalidArgument("closure gate: no optimizer");
  CAIRN_RETURN_IF_ERROR(options_.Validate());
  ++summary.optimizer_updates;
  CAIRN_RETURN_IF_ERROR(optimizer_->Update(budget, &summary.last_update));

  CAIRN_RETURN_IF_ERROR(EstimateUnitVariance());
  summary.unit_variance = unit_variance_;

  // The new closures, each alone at the map of the trusted data, then with support.
  std::vector<size_t> accepted;
  std::vector<size_t> fresh;
  fresh.swap(pending_);
  // On failure the closures not decided yet (those judged acceptable included) stay pending.
  const auto keep_undecided = [&](const Status& status) {
    for (size_t c : fresh) {
      if (closures_[c].verdict == ClosureVerdict::kPending) pending_.push_back(c);
    }
    return status;
  };
  for (size_t c : fresh) {
    const Status status = Judge(c, /*recheck=*/false, &accepted, &summary);
    if (!status.ok()) return keep_undecided(status);
    if (closures_[c].verdict == ClosureVerdict::kDeferred) deferred_.push_back(c);
  }
  const Status supported = Support(fresh, &accepted, &summary);
  if (!supported.ok()) return keep_undecided(supported);
  if (!accepted.empty()) {
    CAIRN_RETURN_IF_ERROR(Accept(accepted, budget, &summary));
    // The map moved: the deferred closures judged again, the revived ones added.
    accepted.clear();
    for (size_t c : deferred_)
      CAIRN_RETURN_IF_ERROR(Judge(c, /*recheck=*/true, &accepted, &summary));
    if (!accepted.empty()) {
      CAIRN_RETURN_IF_ERROR(Accept(accepted, budget, &summary));
    } else {
      deferred_.erase(std::remove_if(deferred_.begin(), deferred_.end(),
                                     [&](size_t c) {
                                       return closures_[c].verdict != ClosureVerdict::kDeferred;
                                     }),
                      deferred_.end());
    }
  }
  while (deferred_.size() > static_cast<size_t>(options_.max_deferred)) {
    closures_[deferred_.front()].verdict = ClosureVerdict::kRejected;
    ++summary.rejected;
    deferred_.erase(deferred_.begin());
  }
  summary.deferred = static_cast<int>(deferred_.size());
  summary.seconds = SecondsSince(start);
  return Status::Ok();
}

}  // namespace cairn
