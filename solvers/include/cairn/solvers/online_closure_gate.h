#ifndef CAIRN_SOLVERS_ONLINE_CLOSURE_GATE_H_
#define CAIRN_SOLVERS_ONLINE_CLOSURE_GATE_H_

#include <cstdint>
#include <map>
#include <vector>

#include "cairn/core/factor.h"
#include "cairn/core/status.h"
#include "cairn/core/vertex.h"
#include "cairn/solvers/incremental_optimizer.h"

namespace cairn {

// Loop closures judged on arrival against the incremental map: the online counterpart of
// OptimizeRejectingInconsistent, for a front-end that hands its raw closures over.
//
// The front-end adds what it trusts (vertices, odometry, priors) to the IncrementalOptimizer
// directly and offers its loop closures here. Update updates the map with the trusted data, then
// judges each closure offered since by IncrementalOptimizer::GateDistance at that map: its
// distance d (the chi2 it would add, the map's uncertainty included) and its leverage (how much
// more uncertain the map is along it than the closure itself). With q the chi-square quantile of
// the closure's error size at `accept_probability`:
//   d > reject_scale * q                rejected;
//   d <= q and leverage <= max_leverage accepted: the map knows the closure's relative pose
//                                       well enough that a wrong one would fail the test;
//   d <= q, near an accepted closure    accepted: its ends lie within `support_window` ids of
//                                       an accepted closure's (|i1 - i2| + |j1 - j2|), so the
//                                       map it fits holds that closure and the odometry between
//                                       them (pairwise consistency, through the map);
//   otherwise                           deferred.
// Where the map is uncertain and no accepted closure is near (the first closure of a loop),
// agreeing with it proves little, so a deferred closure that fits (d <= q) needs support: a new
// closure and a deferred one near each other that pass the gate together (their joint distance
// within the quantile of their summed error sizes: they agree with each other through the
// odometry) are accepted both. Accepted closures are added to the optimizer and the map updated
// with them; the map moved, so the deferred closures are judged again by the same rules, without
// the support test (a later closure that moved the map to a deferred one revives it); a deferred
// closure is rejected when its `max_rechecks`-th re-judgement does not accept it, and the oldest
// beyond `max_deferred`. A closure the map cannot judge (GateDistance's infinite leverage: a
// vertex without factors, two components not both anchored) is the only tie between what it
// joins: it is accepted if it fits (d = 0), one per judgement round, the others deferred and
// judged again once it is in the map (a tie neither supports nor is supported; a deferred tie
// waits for a round that accepts a closure). Retract an accepted closure through Retract, so that
// its verdict and the near-accepted rule follow. A closure whose vertex was removed after it was
// offered is rejected when judged.
//
// Not thread-safe; the optimizer is not owned and must outlive the gate.
struct ClosureGateOptions {
  double accept_probability = 0.9999;  // in (0, 1)
  double reject_scale = 10.0;          // >= 1
  // Measured (docs/benchmarks.md, "Online: loop closures judged on arrival"): with 16,
  // Manhattan ends 0.24 m off (true closures the map cannot check yet wait too long); 1000 gives
  // the same rows, 40-60% slower per step; without a bound intel at 50% accepts wrong closures.
  double max_leverage = 100.0;  // >= 0
  // Measured (the same section): 10 keeps intel up to 90% random outliers but loses 6.7% of
  // Manhattan's true closures (0.046 m); 100 keeps Manhattan's (98.8%) but lets intel at 50-90%
  // accept wrong ones; 30 keeps 97.8% of Manhattan's and intel up to 70%.
  int support_window = 30;  // >= 0
  int max_rechecks = 5;     // >= 1
  int max_deferred = 100;   // >= 0
  // Judge with the map's a-posteriori covariance: distances divided by the variance of unit
  // weight (IncrementalOptimizer::VarianceOfUnitWeight) where it is below 1 and the redundancy
  // at least 50, re-estimated whenever the factors grew by 5%. Pessimistic information (intel's
  // and city10000's, ~50x) otherwise widens every gate as much.
  bool use_unit_variance = true;

  Status Validate() const;
};

enum class ClosureVerdict { kPending, kAccepted, kDeferred, kRejected, kRetracted };
const char* ClosureVerdictName(ClosureVerdict verdict);

struct OfferedClosure {
  Factor factor;
  ClosureVerdict verdict = ClosureVerdict::kPending;
  double distance = 0.0;   // at its last judgement (over the variance of unit weight used)
  double leverage = 0.0;   // at its last judgement
  double threshold = 0.0;  // q of its error size
  int judgements = 0;
  bool supported = false;  // accepted with a supporting closure
  bool revived = false;    // accepted at a re-judgement after it was deferred
  int64_t key = -1;        // IncrementalOptimizer's key once accepted
};

struct ClosureGateSummary {
  int judged = 0;    // single judgements this Update (new closures and deferred ones)
  int pairs = 0;     // joint judgements (support)
  int accepted = 0;  // this Update, supported and revived ones included
  int supported = 0;
  int revived = 0;
  int rejected = 0;
  int deferred = 0;            // deferred after this Update (all, not only new ones)
  double unit_variance = 1.0;  // the distances' divisor this Update
  int optimizer_updates = 0;   // IncrementalOptimizer::Update calls (1 to 3)
  int iterations = 0;          // over them
  bool converged = true;       // every one of them
  UpdateSummary last_update;   // of the last of them
  double gate_seconds = 0.0;   // judging (GateDistance), wall
  double seconds = 0.0;        // the whole Update, wall
};

class OnlineClosureGate {
 public:
  explicit OnlineClosureGate(IncrementalOptimizer* optimizer, ClosureGateOptions options = {});

  // A loop closure to judge at the next Update; checked now as IncrementalOptimizer::AddFactor
  // would check it (on failure nothing changes). `ticket` (may be null): its index in closures().
  Status Offer(Factor closure, int64_t* ticket = nullptr);

  // Updates the map with the trusted data, judges the offered and deferred closures and updates
  // again with those accepted (`budget` applies to each IncrementalOptimizer::Update; once its
  // callback returns false, nothing more is judged or updated: the closures not judged yet wait
  // for the next Update, the deferred ones for the next that accepts a closure). Fails on invalid
  // options and when the optimizer fails (an Update, a gate distance, an AddFactor); the
  // closures not decided then stay pending, those deferred stay deferred.
  Status Update(const UpdateBudget& budget = {}, ClosureGateSummary* summary = nullptr);

  // Removes an accepted closure from the optimizer (call its Update, or this gate's, after);
  // its verdict becomes kRetracted, also when the factor was already removed from the
  // optimizer directly. NotFound unless `ticket` is an accepted closure.
  Status Retract(int64_t ticket);

  // Every closure offered, in the order offered.
  const std::vector<OfferedClosure>& closures() const { return closures_; }

 private:
  // What one judgement round accepts: closures (with whether each is a re-judgement) and which
  // of them came with support; `tie`: an unjudgeable closure is among them.
  struct Round {
    std::vector<size_t> accepted;
    std::vector<bool> revived;
    std::vector<size_t> supported;
    bool tie = false;
  };
  // Re-estimates unit_variance_ when the factors grew enough (use_unit_variance).
  Status EstimateUnitVariance();
  // Judges closure `c` alone at the current map: its verdict, or into `round` when it passes.
  Status Judge(size_t c, bool recheck, Round* round, ClosureGateSummary* summary);
  // Adds the pairs of fitting deferred closures (one of them in `fresh`) that pass together.
  Status Support(const std::vector<size_t>& fresh, Round* round, ClosureGateSummary* summary);
  // Adds the round's closures to the optimizer and updates it.
  Status Accept(const Round& round, const UpdateBudget& budget, ClosureGateSummary* summary);
  Status OptimizerUpdate(const UpdateBudget& budget, ClosureGateSummary* summary);
  // Update's judgements of `fresh` and of the deferred closures, and their acceptance.
  Status JudgeAndAccept(const std::vector<size_t>& fresh, const UpdateBudget& budget,
                        ClosureGateSummary* summary);
  // After JudgeAndAccept, whatever it returned: undecided fresh closures pending again,
  // deferred_ holding exactly the deferred ones.
  void Tidy(const std::vector<size_t>& fresh);
  // Whether two closures' ends lie within support_window ids of each other.
  bool Near(const Factor& a, const Factor& b) const;
  // Whether an accepted closure lies near `closure`.
  bool NearAnAccepted(const Factor& closure) const;

  IncrementalOptimizer* optimizer_;
  ClosureGateOptions options_;
  std::vector<OfferedClosure> closures_;
  std::vector<size_t> pending_;                      // offered, not judged yet
  std::vector<size_t> deferred_;                     // oldest first
  std::multimap<VertexId, VertexId> accepted_ends_;  // accepted closures' (low, high) ids
  double unit_variance_ = 1.0;                       // the distances' divisor (use_unit_variance)
  int unit_variance_factors_ = 0;  // the optimizer's factors when it was estimated
  bool stopped_ = false;           // the caller's callback asked this Update to stop
};

}  // namespace cairn

#endif  // CAIRN_SOLVERS_ONLINE_CLOSURE_GATE_H_
