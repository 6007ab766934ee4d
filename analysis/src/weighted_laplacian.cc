#include "cairn/analysis/weighted_laplacian.h"

#include "laplacian_entries.h"

namespace cairn {
namespace {

double EdgeWeight(const WeightedEdge& e, LaplacianPart part) {
  return part == LaplacianPart::kTranslation ? e.translation : e.rotation;
}

}  // namespace

Status BuildWeightedLaplacian(const GraphStructure& structure, LaplacianPart part,
                              Eigen::SparseMatrix<double>* laplacian) {
  CAIRN_RETURN_IF_ERROR(ValidateGraphStructure(structure));
  const int n = structure.vertex_count();
  std::vector<Eigen::Triplet<double>> triplets;
  triplets.reserve(4 * structure.edges.size());
  for (const WeightedEdge& e : structure.edges) {
    const double w = EdgeWeight(e, part);
    internal::AppendEdgeEntries(e.from, e.to, w, &triplets);
  }
  laplacian->resize(n, n);
  laplacian->setFromTriplets(triplets.begin(), triplets.end());
  return Status::Ok();
}

Status BuildReducedLaplacian(const GraphStructure& structure, LaplacianPart part,
                             ReducedLaplacian* reduced) {
  CAIRN_RETURN_IF_ERROR(ValidateGraphStructure(structure));
  const int n = structure.vertex_count();
  const std::vector<bool>& removed = part == LaplacianPart::kTranslation
                                         ? structure.translation_removed
                                         : structure.rotation_removed;
  const std::vector<double>& ground = part == LaplacianPart::kTranslation
                                          ? structure.ground_translation
                                          : structure.ground_rotation;
  reduced->row_of.assign(n, -1);
  reduced->vertex_of_row.clear();
  for (int i = 0; i < n; ++i) {
    if (removed[i]) continue;
    reduced->row_of[i] = static_cast<int>(reduced->vertex_of_row.size());
    reduced->vertex_of_row.push_back(i);
  }
  const std::vector<int>& row = reduced->row_of;
  std::vector<Eigen::Triplet<double>> triplets;
  triplets.reserve(4 * structure.edges.size() + n);
  for (const WeightedEdge& e : structure.edges) {
    const double w = EdgeWeight(e, part);
    internal::AppendEdgeEntries(row[e.from], row[e.to], w, &triplets);
  }
  for (int i = 0; i < n; ++i) {
    if (row[i] >= 0 && ground[i] > 0.0) triplets.emplace_back(row[i], row[i], ground[i]);
  }
  const int m = static_cast<int>(reduced->vertex_of_row.size());
  reduced->matrix.resize(m, m);
  reduced->matrix.setFromTriplets(triplets.begin(), triplets.end());
  return Status::Ok();
}

Status WeightedDegrees(const GraphStructure& structure, LaplacianPart part,
                       std::vector<double>* degrees) {
  CAIRN_RETURN_IF_ERROR(ValidateGraphStructure(structure));
  degrees->assign(structure.vertex_count(), 0.0);
  const std::vector<double>& ground = part == LaplacianPart::kTranslation
                                          ? structure.ground_translation
                                          : structure.ground_rotation;
  for (const WeightedEdge& e : structure.edges) {
    (*degrees)[e.from] += EdgeWeight(e, part);
    (*degrees)[e.to] += EdgeWeight(e, part);
  }
  for (int i = 0; i < structure.vertex_count(); ++i) (*degrees)[i] += ground[i];
  return Status::Ok();
}

Status ComputeTOptimality(const GraphStructure& structure, double* t_optimality) {
  std::vector<double> translation, rotation;
  CAIRN_RETURN_IF_ERROR(WeightedDegrees(structure, LaplacianPart::kTranslation, &translation));
  CAIRN_RETURN_IF_ERROR(WeightedDegrees(structure, LaplacianPart::kRotation, &rotation));
  double sum = 0.0;
  for (int i = 0; i < structure.vertex_count(); ++i) {
    if (!structure.translation_removed[i]) sum += structure.translation_dim * translation[i];
    if (!structure.rotation_removed[i]) sum += structure.rotation_dim * rotation[i];
  }
  *t_optimality = sum;
  return Status::Ok();
}

}  // namespace cairn
