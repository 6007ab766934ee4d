#ifndef CAIRN_SOLVERS_CHORDAL_INITIALIZATION_H_
#define CAIRN_SOLVERS_CHORDAL_INITIALIZATION_H_

#include "cairn/core/pose_graph.h"
#include "cairn/core/status.h"

namespace cairn {

// Chordal initialization (Carlone et al., "Initialization techniques for 3D SLAM", ICRA 2015):
//  1. rotations: minimize sum_ij w_ij ||R_i Z_ij - R_j||_F^2 over unconstrained matrices (a
//     linear least-squares problem, one sparse Cholesky factorization shared by the rows of R),
//     then project each to the nearest rotation (SVD; SO(2) by normalizing);
//  2. translations: minimize sum_ij ||t_j - t_i - R_i t_ij||^2 weighted by the translation
//     information rotated into the world frame, with the rotations of step 1 (linear again).
// Each connected component keeps its gauge vertex (a fixed vertex, else the lowest id) where it
// is; w_ij is the mean diagonal of the factor's rotation information.
//
// Uses binary factors whose type has predict_forward (their measurement is predict_forward
// applied to the identity) and whose information is ordered [translation, rotation] with
// error_size equal to the vertices' tangent size, as the built-in relative-pose factors; other
// factors are ignored. Vertices no such factor reaches keep their estimates. Sparse algebra:
// CHOLMOD's supernodal Cholesky in the vertex order ChooseEliminationOrder picks. Poses only: a
// graph with another vertex (a landmark) is refused (FailedPrecondition "chordal initialization
// needs pose vertices ..., vertex 7 is VERTEX_XY").
Status InitializeChordal(PoseGraph* graph);

}  // namespace cairn

#endif  // CAIRN_SOLVERS_CHORDAL_INITIALIZATION_H_
