#ifndef CAIRN_SOLVERS_PRIOR_ALIGNMENT_H_
#define CAIRN_SOLVERS_PRIOR_ALIGNMENT_H_

#include "cairn/core/pose_graph.h"
#include "cairn/core/status.h"

namespace cairn {

// How each component was moved (components without priors or with a FIX'd vertex: none).
struct PriorAlignmentReport {
  int rigid = 0;       // the least-squares rigid transform of >= 2 (SE2) / 3 (SE3) prior positions
  int pose = 0;        // one full pose prior made exact (positions too few or collinear)
  int translated = 0;  // the mean offset only (one prior position, or collinear SE3 positions)
};

// Moves each connected component rigidly onto its absolute priors (the factors whose type has
// predict_absolute), for an initial guess built in the frame of the component's gauge vertex
// (InitializeFromSpanningTree, InitializeChordal), which ignores where the priors put the map:
//  - prior positions on >= 2 distinct vertices (SE2) or >= 3 not on one line (SE3): the rotation
//    and translation (no scale) mapping their estimated positions onto the priors' positions
//    with the least squared distance (Eigen::umeyama, unweighted; a vertex with several priors
//    counts once per prior);
//  - else a full pose prior: the transform putting its vertex at its pose (the first in factor
//    order);
//  - else the mean offset of the prior positions, as a translation. Components with a FIX'd vertex
//    are left alone (they are anchored where they are), as are components mixing SE2 and SE3 or
//    holding a variable other than a pose or a built-in point (VERTEX_XY with SE2 poses,
//    VERTEX_TRACKXYZ with SE3 poses: points move with their poses). Relative poses inside a
//    component do not change. Fails (graph untouched) only on non-finite estimates.
Status AlignToAbsolutePriors(PoseGraph* graph, PriorAlignmentReport* report);

}  // namespace cairn

#endif  // CAIRN_SOLVERS_PRIOR_ALIGNMENT_H_
