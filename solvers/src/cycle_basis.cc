#include "cairn/solvers/cycle_basis.h"

#include <algorithm>
#include <string>
#include <utility>

#include "cairn/core/enum_names.h"
#include "cairn/solvers/gauge.h"

namespace cairn {

bool CycleBasis::TreePath(int from, int to, std::vector<CycleStep>* steps) const {
  steps->clear();
  const int n = static_cast<int>(component.size());
  if (from < 0 || to < 0 || from >= n || to >= n) return false;
  if (component[from] < 0 || component[from] != component[to]) return false;
  // Up from `from` to the common ancestor (child -> parent steps); the `to` side is collected
  // the same way and appended reversed, as parent -> child steps.
  std::vector<CycleStep> down;
  int u = from, v = to;
  while (u != v) {
    if (depth[u] >= depth[v]) {
      steps->push_back({parent_factor[u], up_is_forward[u]});
      u = parent_vertex[u];
    } else {
      down.push_back({parent_factor[v], !up_is_forward[v]});
      v = parent_vertex[v];
    }
  }
  steps->insert(steps->end(), down.rbegin(), down.rend());
  return true;
}

namespace {

// kShortCycles: rewrites basis->loops (their loop factors unchanged). `ends`, `offset` and
// `incident` are the binary factors' endpoint indices and the compressed adjacency.
void ShortenLoops(const std::vector<std::pair<int, int>>& ends, const std::vector<int>& offset,
                  const std::vector<int>& incident, CycleBasis* basis) {
  const int n = static_cast<int>(offset.size()) - 1;
  std::vector<bool> usable(ends.size(), false);  // forest factors and loop factors closed so far
  for (int f : basis->tree_factors) usable[f] = true;
  std::vector<int> order(basis->loops.size());
  for (size_t l = 0; l < order.size(); ++l) order[l] = static_cast<int>(l);
  std::stable_sort(order.begin(), order.end(), [basis](int x, int y) {
    return basis->loops[x].size() < basis->loops[y].size();  // loop factors are in index order
  });
  // BFS state; `seen` holds the stamp of the search that reached a vertex (no clearing).
  std::vector<int> seen(n, -1), reached_by(n, -1), queue;
  queue.reserve(n);
  for (int l : order) {
    const int f = basis->loop_factors[l];
    const int a = ends[f].first, b = ends[f].second;
    usable[f] = true;  // closed by this loop; never part of it (it is its first step)
    if (a == b) continue;
    queue.clear();
    queue.push_back(b);
    seen[b] = l;
    for (size_t head = 0; head < queue.size() && seen[a] != l; ++head) {
      const int current = queue[head];
      for (int k = offset[current]; k < offset[current + 1]; ++k) {
        const int g = incident[k];
        if (!usable[g] || g == f) continue;
        const int next = ends[g].first == current ? ends[g].second : ends[g].first;
        if (seen[next] == l) continue;
        seen[next] = l;
        reached_by[next] = g;
        queue.push_back(next);
      }
    }
    // The forest joins a and b, so the search reached a; walk back to b.
    std::vector<CycleStep> back;  // collected from a towards b; each step already points b -> a
    for (int v = a; v != b;) {
      const int g = reached_by[v];
      const int previous = ends[g].first == v ? ends[g].second : ends[g].first;
      back.push_back({g, ends[g].first == previous});  // traversed previous -> v
      v = previous;
    }
    std::vector<CycleStep>& loop = basis->loops[l];
    loop.resize(1);
    loop.insert(loop.end(), back.rbegin(), back.rend());
  }
}

// The binary factors' endpoint indices and the compressed adjacency (factor ids per vertex).
struct Adjacency {
  std::vector<std::pair<int, int>> ends;  // per factor; -1 for unary ones
  std::vector<int> degree;                // per vertex
  std::vector<int> offset;                // vertex i's factors: incident[offset[i], offset[i + 1])
  std::vector<int> incident;
};

// Fails on a factor joining more than two vertices.
Status BuildAdjacency(const PoseGraph& graph, Adjacency* adjacency) {
  const std::vector<Factor>& factors = graph.factors();
  const int n = static_cast<int>(graph.vertices().size());
  // Endpoint indices of every binary factor; -1 for unary ones.
  std::vector<std::pair<int, int>>& ends = adjacency->ends;
  std::vector<int>& degree = adjacency->degree;
  ends.assign(factors.size(), {-1, -1});
  degree.assign(n, 0);
  for (size_t f = 0; f < factors.size(); ++f) {
    if (factors[f].vertices.size() > 2) {
      return Status::InvalidArgument("factor " + std::to_string(f) + " (" + factors[f].tag +
                                     ") joins " + std::to_string(factors[f].vertices.size()) +
                                     " vertices: a cycle basis needs binary factors");
    }
    if (factors[f].vertices.size() != 2) continue;
    ends[f] = {graph.VertexIndex(factors[f].vertices[0]),
               graph.VertexIndex(factors[f].vertices[1])};
    ++degree[ends[f].first];
    ++degree[ends[f].second];
  }
  // Compressed adjacency (factor ids per vertex), O(E).
  std::vector<int>& offset = adjacency->offset;
  offset.assign(n + 1, 0);
  for (int i = 0; i < n; ++i) offset[i + 1] = offset[i] + degree[i];
  std::vector<int>& incident = adjacency->incident;
  incident.assign(offset[n], 0);
  std::vector<int> fill(offset.begin(), offset.end() - 1);
  for (size_t f = 0; f < factors.size(); ++f) {
    if (ends[f].first < 0) continue;
    incident[fill[ends[f].first]++] = static_cast<int>(f);
    incident[fill[ends[f].second]++] = static_cast<int>(f);
  }
  return Status::Ok();
}

// The breadth-first spanning forest (out's roots, component, parents, depths, bfs_order,
// tree_factors); `*in_tree` flags its factors.
void GrowForest(const PoseGraph& graph, const Adjacency& adjacency, CycleBasis* basis,
                std::vector<bool>* in_tree) {
  const std::vector<std::pair<int, int>>& ends = adjacency.ends;
  const std::vector<int>& offset = adjacency.offset;
  const std::vector<int>& incident = adjacency.incident;
  CycleBasis& out = *basis;
  // Roots in the order of the graph's components: each one's gauge root (gauge.h: a FIX'd
  // vertex of lowest id, else its gauge vertex: a pose graph's lowest id).
  in_tree->assign(graph.factors().size(), false);
  for (const GaugeChoice::Component& component : ChooseGauge(GaugeInputOf(graph)).components) {
    const std::vector<int>& members = component.nodes;
    if (adjacency.degree[members.front()] == 0 && members.size() == 1) continue;  // isolated vertex
    const int root = component.root;
    const int c = static_cast<int>(out.roots.size());
    out.roots.push_back(root);
    out.component[root] = c;
    size_t head = out.bfs_order.size();
    out.bfs_order.push_back(root);
    while (head < out.bfs_order.size()) {
      const int current = out.bfs_order[head++];
      for (int k = offset[current]; k < offset[current + 1]; ++k) {
        const int f = incident[k];
        const int next = ends[f].first == current ? ends[f].second : ends[f].first;
        if (out.component[next] >= 0) continue;
        out.component[next] = c;
        out.parent_factor[next] = f;
        out.parent_vertex[next] = current;
        out.depth[next] = out.depth[current] + 1;
        out.up_is_forward[next] = ends[f].first == next;
        (*in_tree)[f] = true;
        out.tree_factors.push_back(f);
        out.bfs_order.push_back(next);
      }
    }
  }
}

// One loop per binary factor off the forest: the factor, then the tree path back.
void AddFundamentalLoops(const Adjacency& adjacency, const std::vector<bool>& in_tree,
                         CycleBasis* out) {
  const std::vector<std::pair<int, int>>& ends = adjacency.ends;
  for (size_t f = 0; f < ends.size(); ++f) {
    if (ends[f].first < 0 || in_tree[f]) continue;
    const int a = ends[f].first, b = ends[f].second;
    std::vector<CycleStep> loop = {{static_cast<int>(f), true}};
    std::vector<CycleStep> path;
    out->TreePath(b, a, &path);  // b -> a along the tree
    loop.insert(loop.end(), path.begin(), path.end());
    out->loop_factors.push_back(static_cast<int>(f));
    out->loops.push_back(std::move(loop));
  }
}

}  // namespace

constexpr internal::EnumName<CycleBasisKind> kCycleBasisKindNames[] = {
    {CycleBasisKind::kFundamental, "fundamental"}, {CycleBasisKind::kShortCycles, "short"}};

CAIRN_ENUM_NAME_FUNCTIONS(CycleBasisKind, kCycleBasisKindNames, "cycle basis", ParseCycleBasisKind,
                          CycleBasisKindName)

Status BuildCycleBasis(const PoseGraph& graph, CycleBasis* basis, CycleBasisKind kind) {
  const int n = static_cast<int>(graph.vertices().size());
  CycleBasis out;
  out.component.assign(n, -1);
  out.parent_factor.assign(n, -1);
  out.parent_vertex.assign(n, -1);
  out.depth.assign(n, 0);
  out.up_is_forward.assign(n, false);
  Adjacency adjacency;
  CAIRN_RETURN_IF_ERROR(BuildAdjacency(graph, &adjacency));
  std::vector<bool> in_tree;
  GrowForest(graph, adjacency, &out, &in_tree);
  AddFundamentalLoops(adjacency, in_tree, &out);
  if (kind == CycleBasisKind::kShortCycles)
    ShortenLoops(adjacency.ends, adjacency.offset, adjacency.incident, &out);
  *basis = std::move(out);
  return Status::Ok();
}

}  // namespace cairn
