#include "cairn/solvers/online_closure_gate.h"

#include <algorithm>
#include <chrono>
#include <cmath>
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
  if (ticket != nullptr) *ticket = static_cast<int64_t>(closures_.size());
  pending_.push_back(closures_.size());
  closures_.push_back(std::move(offered));
  return Status::Ok();
}

Status OnlineClosureGate::Judge(size_t c, std::vector<size_t>* accepted,
                                ClosureGateSummary* summary) {
  OfferedClosure& closure = closures_[c];
  if (closure.threshold == 0.0) {
    // Offer checked the factor: its type is registered.
    const int size = optimizer_->registry().Find(closure.factor.tag)->error_size;
    closure.threshold = ChiSquareQuantile(size, options_.accept_probability);
  }
  // A vertex removed since the closure was offered: it can no longer be added.
  if (!optimizer_->CheckFactor(closure.factor).ok()) {
    closure.verdict = ClosureVerdict::kRejected;
    closure.distance = std::numeric_limits<double>::infinity();
    ++summary->rejected;
    return Status::Ok();
  }
  const auto start = std::chrono::steady_clock::now();
  const Status gated = optimizer_->GateDistance(closure.factor, &closure.distance);
  summary->gate_seconds += SecondsSince(start);
  CAIRN_RETURN_IF_ERROR(gated.WithPrefix("closure " + std::to_string(c)));
  ++closure.judgements;
  ++summary->judged;
  const bool recheck = closure.verdict == ClosureVerdict::kDeferred;
  if (closure.distance <= closure.threshold) {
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

Status OnlineClosureGate::Accept(const std::vector<size_t>& accepted, const UpdateBudget& budget,
                                 ClosureGateSummary* summary) {
  for (size_t c : accepted) {
    OfferedClosure& closure = closures_[c];
    CAIRN_RETURN_IF_ERROR(optimizer_->AddFactor(closure.factor, &closure.key));
    closure.verdict = ClosureVerdict::kAccepted;
    ++summary->accepted;
    if (closure.revived) ++summary->revived;
  }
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

  // The new closures, each at the map of the trusted data.
  std::vector<size_t> accepted;
  std::vector<size_t> judged;
  judged.swap(pending_);
  for (size_t k = 0; k < judged.size(); ++k) {
    const Status status = Judge(judged[k], &accepted, &summary);
    if (!status.ok()) {
      pending_.assign(judged.begin() + static_cast<std::ptrdiff_t>(k), judged.end());
      return status;
    }
    if (closures_[judged[k]].verdict == ClosureVerdict::kDeferred) deferred_.push_back(judged[k]);
  }
  if (!accepted.empty()) {
    CAIRN_RETURN_IF_ERROR(Accept(accepted, budget, &summary));
    // The map moved: the deferred closures judged again, the revived ones added.
    accepted.clear();
    std::vector<size_t> still;
    for (size_t c : deferred_) {
      // New ones were judged at the map before this Update's closures; all see the new map.
      CAIRN_RETURN_IF_ERROR(Judge(c, &accepted, &summary));
      if (closures_[c].verdict == ClosureVerdict::kDeferred && !closures_[c].revived)
        still.push_back(c);
    }
    deferred_.swap(still);
    if (!accepted.empty()) CAIRN_RETURN_IF_ERROR(Accept(accepted, budget, &summary));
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
