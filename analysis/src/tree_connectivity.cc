#include "cairn/analysis/tree_connectivity.h"

#include "cairn/analysis/weighted_laplacian.h"
#include "cairn/solvers/sparse_cholesky.h"

namespace cairn {

Status SparseLogDeterminant(const Eigen::SparseMatrix<double>& matrix, double* log_det) {
  internal::SparseCholesky cholesky;
  CAIRN_RETURN_IF_ERROR(cholesky.Factorize(matrix));
  *log_det = cholesky.LogDeterminant();
  return Status::Ok();
}

Status ComputeTreeConnectivity(const GraphStructure& structure,
                               TreeConnectivity* tree_connectivity) {
  ReducedLaplacian translation, rotation;
  CAIRN_RETURN_IF_ERROR(
      BuildReducedLaplacian(structure, LaplacianPart::kTranslation, &translation));
  CAIRN_RETURN_IF_ERROR(BuildReducedLaplacian(structure, LaplacianPart::kRotation, &rotation));
  TreeConnectivity out;
  out.reduced_size = static_cast<int>(translation.matrix.rows());
  CAIRN_RETURN_IF_ERROR(SparseLogDeterminant(translation.matrix, &out.translation));
  CAIRN_RETURN_IF_ERROR(SparseLogDeterminant(rotation.matrix, &out.rotation));
  // Unweighted: unit weights, no ground, vertex 0 removed.
  GraphStructure unit = structure;
  for (WeightedEdge& e : unit.edges) e.translation = e.rotation = 1.0;
  std::fill(unit.ground_translation.begin(), unit.ground_translation.end(), 0.0);
  std::fill(unit.ground_rotation.begin(), unit.ground_rotation.end(), 0.0);
  std::fill(unit.translation_removed.begin(), unit.translation_removed.end(), false);
  std::fill(unit.rotation_removed.begin(), unit.rotation_removed.end(), false);
  unit.translation_removed[0] = unit.rotation_removed[0] = true;
  if (unit.vertex_count() == 1) {
    out.unweighted = 0.0;
  } else {
    ReducedLaplacian unweighted;
    CAIRN_RETURN_IF_ERROR(BuildReducedLaplacian(unit, LaplacianPart::kTranslation, &unweighted));
    CAIRN_RETURN_IF_ERROR(SparseLogDeterminant(unweighted.matrix, &out.unweighted));
  }
  *tree_connectivity = out;
  return Status::Ok();
}

}  // namespace cairn
