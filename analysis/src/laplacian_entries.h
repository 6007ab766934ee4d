#ifndef CAIRN_ANALYSIS_SRC_LAPLACIAN_ENTRIES_H_
#define CAIRN_ANALYSIS_SRC_LAPLACIAN_ENTRIES_H_

#include <vector>

#include <Eigen/SparseCore>

namespace cairn::internal {

// The entries of a weighted edge between rows a and b of a reduced Laplacian (-1: the vertex's
// row is removed, anchored): w on each kept diagonal, -w on both off-diagonals when both rows
// are kept. Returns whether both are.
inline bool AppendEdgeEntries(int a, int b, double w,
                              std::vector<Eigen::Triplet<double>>* triplets) {
  if (a >= 0) triplets->emplace_back(a, a, w);
  if (b >= 0) triplets->emplace_back(b, b, w);
  if (a < 0 || b < 0) return false;
  triplets->emplace_back(a, b, -w);
  triplets->emplace_back(b, a, -w);
  return true;
}

}  // namespace cairn::internal

#endif  // CAIRN_ANALYSIS_SRC_LAPLACIAN_ENTRIES_H_
