#ifndef CAIRN_ANALYSIS_TREE_CONNECTIVITY_H_
#define CAIRN_ANALYSIS_TREE_CONNECTIVITY_H_

#include <Eigen/SparseCore>

#include "cairn/analysis/edge_weights.h"
#include "cairn/core/status.h"

namespace cairn {

// Tree-connectivity (Khosoussi et al.): tau_w(G) = log det of the reduced weighted Laplacian =
// log of the weighted number of spanning trees (matrix-tree theorem: with one vertex removed
// and unit weights, det = the number of spanning trees; with weights, the sum over spanning
// trees of the product of their edge weights; ground (prior) weights act as edges to an extra,
// removed vertex). Computed by sparse Cholesky (Eigen SimplicialLLT, AMD ordering), never dense.
struct TreeConnectivity {
  double translation = 0.0;  // tau of the translation-weighted reduced Laplacian
  double rotation = 0.0;     // tau of the rotation-weighted reduced Laplacian
  // log of the number of spanning trees of the unweighted graph (relative-pose edges only, one
  // vertex removed): the structure alone, independent of the information matrices.
  double unweighted = 0.0;
  int reduced_size = 0;  // rows of the translation Laplacian
};

// log det of a symmetric positive-definite sparse matrix; FailedPrecondition when it is not.
Status SparseLogDeterminant(const Eigen::SparseMatrix<double>& matrix, double* log_det);

Status ComputeTreeConnectivity(const GraphStructure& structure,
                               TreeConnectivity* tree_connectivity);

}  // namespace cairn

#endif  // CAIRN_ANALYSIS_TREE_CONNECTIVITY_H_
