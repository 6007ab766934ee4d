// Hand-built GraphStructures for the graph-structure analysis tests.
#ifndef CAIRN_TESTS_CORE_STRUCTURE_TEST_UTIL_H_
#define CAIRN_TESTS_CORE_STRUCTURE_TEST_UTIL_H_

#include <random>
#include <utility>
#include <vector>

#include "cairn/analysis/edge_weights.h"

namespace cairn::testing {

// SE2 structure on n vertices with the given edges (translation weight wt, rotation wr each),
// vertex 0 removed (the gauge), positions on a line 1 m apart.
inline GraphStructure MakeStructure(int n, const std::vector<std::pair<int, int>>& edges,
                                    double wt = 1.0, double wr = 1.0) {
  GraphStructure s;
  s.kind = VertexKind::kSE2;
  s.translation_dim = 2;
  s.rotation_dim = 1;
  for (int i = 0; i < n; ++i) {
    s.ids.push_back(i);
    s.positions.emplace_back(i, 0.0, 0.0);
  }
  for (const auto& [a, b] : edges) s.edges.push_back({a, b, wt, wr});
  s.ground_translation.assign(n, 0.0);
  s.ground_rotation.assign(n, 0.0);
  s.translation_removed.assign(n, false);
  s.rotation_removed.assign(n, false);
  s.translation_removed[0] = s.rotation_removed[0] = true;
  return s;
}

inline std::vector<std::pair<int, int>> CompleteGraph(int n) {
  std::vector<std::pair<int, int>> edges;
  for (int i = 0; i < n; ++i) {
    for (int j = i + 1; j < n; ++j) edges.push_back({i, j});
  }
  return edges;
}

inline std::vector<std::pair<int, int>> CycleGraph(int n) {
  std::vector<std::pair<int, int>> edges;
  for (int i = 0; i < n; ++i) edges.push_back({i, (i + 1) % n});
  return edges;
}

// A path 0-1-...-(n-1) plus `extra` random chords, random weights in [0.5, 2].
inline GraphStructure RandomStructure(int n, int extra, std::mt19937* rng) {
  std::vector<std::pair<int, int>> edges;
  for (int i = 0; i + 1 < n; ++i) edges.push_back({i, i + 1});
  std::uniform_int_distribution<int> vertex(0, n - 1);
  while (extra > 0) {
    const int a = vertex(*rng), b = vertex(*rng);
    if (a == b) continue;
    edges.push_back({a, b});
    --extra;
  }
  GraphStructure s = MakeStructure(n, edges);
  std::uniform_real_distribution<double> weight(0.5, 2.0);
  for (WeightedEdge& e : s.edges) {
    e.translation = weight(*rng);
    e.rotation = weight(*rng);
  }
  return s;
}

}  // namespace cairn::testing

#endif  // CAIRN_TESTS_CORE_STRUCTURE_TEST_UTIL_H_
