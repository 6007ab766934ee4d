#ifndef CAIRN_ANALYSIS_WEIGHTED_LAPLACIAN_H_
#define CAIRN_ANALYSIS_WEIGHTED_LAPLACIAN_H_

#include <vector>

#include <Eigen/SparseCore>

#include "cairn/analysis/edge_weights.h"
#include "cairn/core/status.h"

namespace cairn {

// Which weight of the edges a Laplacian uses.
enum class LaplacianPart { kTranslation, kRotation };

// The weighted Laplacian L = sum over edges of w (e_i - e_j)(e_i - e_j)^T, n x n (analysis
// indices), without ground weights or removals: singular, every row sums to zero.
Status BuildWeightedLaplacian(const GraphStructure& structure, LaplacianPart part,
                              Eigen::SparseMatrix<double>* laplacian);

// The reduced weighted Laplacian: L plus the ground (prior) weights on the diagonal, with the
// removed vertices' rows and columns deleted (Dirichlet). Positive definite for a valid
// structure. `row_of` maps analysis index -> row, -1 for removed vertices.
struct ReducedLaplacian {
  Eigen::SparseMatrix<double> matrix;
  std::vector<int> row_of;
  std::vector<int> vertex_of_row;  // row -> analysis index
};
Status BuildReducedLaplacian(const GraphStructure& structure, LaplacianPart part,
                             ReducedLaplacian* reduced);

// Weighted degree of each vertex (sum of its edge weights, plus its ground weight), analysis order.
Status WeightedDegrees(const GraphStructure& structure, LaplacianPart part,
                       std::vector<double>* degrees);

// T-optimality of the graph-structure FIM approximation blockdiag(L_t (x) I_dt, L_r (x) I_dr)
// over the reduced Laplacians: d_t trace(L_t) + d_r trace(L_r), i.e. the weighted node degrees
// of the non-removed vertices (Chen et al. T-RO 2021). It leaves out the coupling term of the
// exact FIM (the translation rows' dependence on the rotations, which grows with edge length).
Status ComputeTOptimality(const GraphStructure& structure, double* t_optimality);

}  // namespace cairn

#endif  // CAIRN_ANALYSIS_WEIGHTED_LAPLACIAN_H_
