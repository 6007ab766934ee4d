#ifndef CAIRN_SOLVERS_INITIAL_GUESS_H_
#define CAIRN_SOLVERS_INITIAL_GUESS_H_

#include <string>

#include "cairn/core/pose_graph.h"
#include "cairn/core/status.h"
#include "cairn/solvers/prior_alignment.h"

namespace cairn {

// Where a solve starts.
enum class InitialGuess {
  kEstimates,     // the graph's estimates as they are (a file's vertices, a warm start)
  kSpanningTree,  // measurements composed along a spanning tree (spanning_tree.h)
  kChordal,       // chordal relaxation (chordal_initialization.h)
  // The chordal guess, unless the estimates' chi2 is already at most the chordal guess's (a warm
  // start, a file holding an optimum). A chordal start reaches the best known optimum on every
  // dataset measured, where a file's odometry often leads into a wrong minimum (docs/benchmarks.md,
  // "Defaults: no flags"). Under robust kernels the estimates are kept: the chordal relaxation is
  // not robust, and wrong loop closures would pull its guess.
  kAuto,
};

Status ParseInitialGuess(const std::string& name,
                         InitialGuess* guess);     // estimates|spanning_tree|chordal|auto
const char* InitialGuessName(InitialGuess guess);  // inverse of ParseInitialGuess

struct InitialGuessReport {
  InitialGuess used = InitialGuess::kEstimates;  // what kAuto chose; else the one asked for
  double estimates_chi2 = 0.0;                   // chi2 of the estimates before (kAuto only)
  double guess_chi2 = 0.0;                       // chi2 of the guess kept (kAuto only)
  // kAuto when it kept the estimates: why (the chordal guess did not apply, e.g. "robust
  // kernels: ...", landmarks, or its chi2 was not lower).
  std::string fallback_reason;
  bool aligned = false;  // moved onto the absolute priors afterwards
  PriorAlignmentReport alignment;
  double seconds = 0.0;
};

// Replaces the graph's estimates by `guess` (in place: vertices and factors stay where they
// are). A composed guess (spanning tree, chordal) sits in
// the frame of each component's gauge vertex; with `align_to_priors` it is then moved onto the
// component's absolute priors (AlignToAbsolutePriors). Fails with the graph untouched.
Status ApplyInitialGuess(InitialGuess guess, bool align_to_priors, PoseGraph* graph,
                         InitialGuessReport* report);

}  // namespace cairn

#endif  // CAIRN_SOLVERS_INITIAL_GUESS_H_
