#include "hierarchy_impl.h"

#include <algorithm>
#include <set>
#include <utility>
#include <vector>

namespace cairn {

void PoseHierarchy::Impl::ProcessPending(HierarchyStepStats* stats) {
  stats->new_vertices += static_cast<int>(pending_nodes.size());
  if (top() == 0) {
    for (int n : pending_nodes) levels[0].nodes[n].group = -1;
  }
  std::vector<int> nodes;
  std::vector<int> edges;
  nodes.swap(pending_nodes);
  edges.swap(pending_edges);
  ProcessLevel(0, nodes, edges, stats);
  ++version;
}

void PoseHierarchy::Impl::ProcessLevel(int k, const std::vector<int>& new_nodes,
                                       const std::vector<int>& changed_edges,
                                       HierarchyStepStats* stats) {
  if (k >= top()) return;
  std::set<int> leaf_edges;  // level-k edges by which a new node joined a group as a leaf
  const std::vector<int> new_up_nodes = GroupNewNodes(k, new_nodes, &leaf_edges, stats);
  const std::set<std::pair<int, int>> stale = StalePairs(k, changed_edges, leaf_edges);
  const std::vector<int> changed_up = RecomputePairs(k, stale, stats);
  ProcessLevel(k + 1, new_up_nodes, changed_up, stats);
}

std::vector<int> PoseHierarchy::Impl::GroupNewNodes(int k, const std::vector<int>& new_nodes,
                                                    std::set<int>* leaf_edges,
                                                    HierarchyStepStats* stats) {
  Level& low = levels[k];
  Level& up = levels[k + 1];
  const int distance = options.GroupDistance(k);
  std::vector<int> new_up_nodes;
  for (int n : new_nodes) {
    Node& node = low.nodes[n];
    int best = -1;  // neighbour to join through
    for (int e : node.edges) {
      const Edge& edge = low.edges[e];
      if (edge.absolute) continue;
      for (int m : edge.nodes) {
        // Joining through m keeps every member within `distance` hops of the representative.
        if (m == n || low.nodes[m].group < 0 || low.nodes[m].depth >= distance) continue;
        if (best < 0 || low.nodes[m].depth < low.nodes[best].depth ||
            (low.nodes[m].depth == low.nodes[best].depth &&
             low.nodes[m].group < low.nodes[best].group)) {
          best = m;
        }
      }
    }
    if (best >= 0) {
      const int g = low.nodes[best].group;
      node.group = g;
      node.depth = low.nodes[best].depth + 1;
      up.nodes[g].members.push_back(n);
      // Joined by one edge, the node is a leaf of every union of g with a neighbour: it leaves
      // their marginals on the representatives, so g's coarse factors, as they are. That needs
      // the edge to be a relative pose (two nodes, a full-rank error of the pose's size, so
      // eliminating the leaf removes it). Tied in by two or more it closes a loop inside g; those
      // edges (all new) then mark g changed.
      int inside = 0, joined_by = -1;
      for (int e : node.edges) {
        const Edge& edge = low.edges[e];
        if (edge.absolute) continue;
        for (int m : edge.nodes) {
          if (m != n && low.nodes[m].group == g) {
            ++inside;
            joined_by = e;
            break;
          }
        }
      }
      if (inside == 1 && low.edges[joined_by].nodes.size() == 2 &&
          low.edges[joined_by].cost->num_residuals() == TangentSize(kind)) {
        leaf_edges->insert(joined_by);
      }
    } else {
      Node coarse;
      coarse.id = node.id;
      coarse.pose = node.pose;
      coarse.members = {n};
      coarse.representative = n;
      node.group = static_cast<int>(up.nodes.size());
      node.depth = 0;
      up.index.emplace(coarse.id, node.group);
      up.nodes.push_back(std::move(coarse));
      ++up.structure;
      new_up_nodes.push_back(node.group);
      ++stats->new_groups;
    }
  }
  return new_up_nodes;
}

std::set<std::pair<int, int>> PoseHierarchy::Impl::StalePairs(
    int k, const std::vector<int>& changed_edges, const std::set<int>& leaf_edges) const {
  const Level& low = levels[k];
  const Level& up = levels[k + 1];
  std::set<std::pair<int, int>> dirty;
  std::set<int> grown;  // up nodes whose inside changed
  for (int e : changed_edges) {
    const Edge& edge = low.edges[e];
    std::vector<int> groups;
    for (int m : edge.nodes) groups.push_back(low.nodes[m].group);
    std::sort(groups.begin(), groups.end());
    groups.erase(std::unique(groups.begin(), groups.end()), groups.end());
    if (edge.absolute) {
      dirty.emplace(groups[0], groups[0]);
      grown.insert(groups[0]);
    } else if (groups.size() == 1) {
      if (leaf_edges.count(e) == 0) grown.insert(groups[0]);
    } else {
      for (size_t i = 0; i < groups.size(); ++i) {
        for (size_t j = i + 1; j < groups.size(); ++j) dirty.emplace(groups[i], groups[j]);
      }
    }
  }
  for (int g : grown) {
    for (int e : up.nodes[g].edges) {
      const std::vector<int>& ends = up.edges[e].nodes;
      dirty.emplace(ends.front(), ends.back());
    }
  }
  return dirty;
}

}  // namespace cairn
