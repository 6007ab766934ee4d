#include "cairn/solvers/initial_guess.h"

#include <algorithm>
#include <chrono>
#include <limits>

#include "cairn/core/enum_names.h"
#include "cairn/core/spanning_tree.h"
#include "cairn/solvers/chordal_initialization.h"
#include "cairn/solvers/optimizer.h"

namespace cairn {
namespace {

constexpr double kInfiniteChi2 = std::numeric_limits<double>::infinity();

// `graph` with the composed guess `guess` (spanning tree or chordal), aligned onto its priors.
Status Compose(InitialGuess guess, bool align_to_priors, PoseGraph* graph,
               InitialGuessReport* report) {
  if (guess == InitialGuess::kSpanningTree)
    CAIRN_RETURN_IF_ERROR(InitializeFromSpanningTree(graph));
  if (guess == InitialGuess::kChordal) CAIRN_RETURN_IF_ERROR(InitializeChordal(graph));
  if (align_to_priors) {
    CAIRN_RETURN_IF_ERROR(AlignToAbsolutePriors(graph, &report->alignment));
    report->aligned = true;
  }
  return Status::Ok();
}

}  // namespace

constexpr internal::EnumName<InitialGuess> kInitialGuessNames[] = {
    {InitialGuess::kEstimates, "estimates"},
    {InitialGuess::kSpanningTree, "spanning_tree"},
    {InitialGuess::kChordal, "chordal"},
    {InitialGuess::kAuto, "auto"}};

CAIRN_ENUM_NAME_FUNCTIONS(InitialGuess, kInitialGuessNames, "initial guess", ParseInitialGuess,
                          InitialGuessName)

Status ApplyInitialGuess(InitialGuess guess, bool align_to_priors, PoseGraph* graph,
                         InitialGuessReport* report) {
  const auto start = std::chrono::steady_clock::now();
  InitialGuessReport result;
  result.used = guess;
  if (guess != InitialGuess::kEstimates) {
    // The guess is composed on a copy; only the estimates come back, so pointers into the
    // graph stay valid.
    PoseGraph composed = *graph;
    const InitialGuess compose = guess == InitialGuess::kAuto ? InitialGuess::kChordal : guess;
    // kAuto keeps the estimates under robust kernels: the chordal relaxation is not robust, and
    // wrong loop closures would pull its guess away from the inliers' optimum.
    const bool robust =
        std::any_of(graph->factors().begin(), graph->factors().end(),
                    [](const Factor& f) { return f.robust.type != RobustKernel::Type::kNone; });
    const Status composed_status =
        guess == InitialGuess::kAuto && robust
            ? Status::FailedPrecondition("robust kernels: the chordal guess is not robust")
            : Compose(compose, align_to_priors, &composed, &result);
    // kAuto falls back to the estimates where the chordal guess does not apply.
    if (!composed_status.ok() && guess != InitialGuess::kAuto) return composed_status;
    bool keep = composed_status.ok();
    if (guess == InitialGuess::kAuto) {
      // Estimates whose chi2 cannot be evaluated (a non-finite residual) lose to any guess.
      if (!ComputeChi2(*graph, &result.estimates_chi2).ok()) result.estimates_chi2 = kInfiniteChi2;
      if (keep) {
        CAIRN_RETURN_IF_ERROR(ComputeChi2(composed, &result.guess_chi2));
        keep = result.guess_chi2 < result.estimates_chi2;
        if (!keep)
          result.fallback_reason = "the estimates' chi2 is not higher than the chordal guess's";
      } else {
        result.fallback_reason = composed_status.message();
      }
      result.used = keep ? InitialGuess::kChordal : InitialGuess::kEstimates;
      if (!keep) {
        result.guess_chi2 = result.estimates_chi2;
        result.aligned = false;
        result.alignment = PriorAlignmentReport();
      }
    }
    if (keep) {
      for (size_t v = 0; v < composed.vertices().size(); ++v) {
        CAIRN_RETURN_IF_ERROR(
            graph->SetEstimate(composed.vertices()[v].id, composed.vertices()[v].estimate.data()));
      }
    }
  }
  result.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  if (report != nullptr) *report = result;
  return Status::Ok();
}

}  // namespace cairn
