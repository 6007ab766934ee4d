#ifndef CAIRN_SOLVERS_ONLINE_CLOSURE_GATE_H_
#define CAIRN_SOLVERS_ONLINE_CLOSURE_GATE_H_

#include <cstdint>
#include <vector>

#include "cairn/core/factor.h"
#include "cairn/core/status.h"
#include "cairn/solvers/incremental_optimizer.h"

namespace cairn {

// Loop closures judged on arrival against the incremental map: the online counterpart of
// OptimizeRejectingInconsistent's map gate, for a front-end that hands its raw closures over.
//
// The front-end adds what it trusts (vertices, odometry, priors) to the IncrementalOptimizer
// directly and offers its loop closures here. Update updates the map with the trusted data,
// then judges each closure offered since by its distance from the map
// (IncrementalOptimizer::GateDistance: r^T (I + J C J^T)^-1 r, the chi2 it would add, with the
// map's uncertainty C). With q the chi-square quantile of the closure's error size at
// `accept_probability`:
//   distance <= q                  accepted: added to the optimizer, the map updated with it;
//   distance > reject_scale * q    rejected;
//   in between                     deferred: kept aside and judged again after every Update
//                                  that accepted closures (a later closure moves the map: a
//                                  deferred one that then agrees is revived and added),
//                                  rejected when its `max_rechecks`-th re-judgement does not
//                                  accept it.
// A closure whose vertices the map does not relate yet (different components, a vertex without
// factors) has distance 0: it is accepted (nothing could judge it). Accepted closures are not
// judged again: retract one with IncrementalOptimizer::RemoveFactor(key). A closure whose vertex
// was removed after it was offered is rejected when judged.
//
// Not thread-safe; the optimizer is not owned and must outlive the gate.
struct ClosureGateOptions {
  double accept_probability = 0.9999;  // in (0, 1)
  double reject_scale = 10.0;          // >= 1
  int max_rechecks = 5;                // >= 1
  // The most closures kept deferred; beyond it the oldest is rejected. >= 0.
  int max_deferred = 1000;

  Status Validate() const;
};

enum class ClosureVerdict { kPending, kAccepted, kDeferred, kRejected };
const char* ClosureVerdictName(ClosureVerdict verdict);

struct OfferedClosure {
  Factor factor;
  ClosureVerdict verdict = ClosureVerdict::kPending;
  double distance = 0.0;   // at its last judgement
  double threshold = 0.0;  // q of its error size
  int judgements = 0;
  bool revived = false;  // accepted after it was deferred
  int64_t key = -1;      // IncrementalOptimizer's key once accepted
};

struct ClosureGateSummary {
  int judged = 0;    // judgements this Update (new closures and deferred ones)
  int accepted = 0;  // this Update, revived ones included
  int revived = 0;
  int rejected = 0;
  int deferred = 0;           // deferred after this Update (all, not only new ones)
  int optimizer_updates = 0;  // IncrementalOptimizer::Update calls (1 to 3)
  UpdateSummary last_update;  // of the last of them
  double gate_seconds = 0.0;  // judging (GateDistance), wall
  double seconds = 0.0;       // the whole Update, wall
};

class OnlineClosureGate {
 public:
  OnlineClosureGate(IncrementalOptimizer* optimizer, ClosureGateOptions options = {});

  // A loop closure to judge at the next Update; checked now as IncrementalOptimizer::AddFactor
  // would check it (on failure nothing changes). `ticket` (may be null): its index in closures().
  Status Offer(Factor closure, int64_t* ticket = nullptr);

  // Updates the map with the trusted data, judges the offered and deferred closures and updates
  // again with those accepted (`budget` applies to each IncrementalOptimizer::Update). Fails on
  // invalid options or when an optimizer Update fails (the closures it had not judged yet stay
  // pending).
  Status Update(const UpdateBudget& budget = {}, ClosureGateSummary* summary = nullptr);

  // Every closure offered, in the order offered.
  const std::vector<OfferedClosure>& closures() const { return closures_; }

 private:
  // Judges closure `c` at the current map; appends it to `*accepted` when it passes.
  Status Judge(size_t c, std::vector<size_t>* accepted, ClosureGateSummary* summary);
  Status Accept(const std::vector<size_t>& accepted, const UpdateBudget& budget,
                ClosureGateSummary* summary);

  IncrementalOptimizer* optimizer_;
  ClosureGateOptions options_;
  std::vector<OfferedClosure> closures_;
  std::vector<size_t> pending_;   // offered, not judged yet
  std::vector<size_t> deferred_;  // oldest first
};

}  // namespace cairn

#endif  // CAIRN_SOLVERS_ONLINE_CLOSURE_GATE_H_
