// Grouping invariants (item 1): every node in exactly one group per level, groups connected
// through their own members' edges, the representative a member, members within the level's
// hop distance of it; and coarse edges exactly between groups connected one level down.
#include <map>
#include <queue>
#include <random>
#include <set>

#include "hierarchy/hierarchy_test_util.h"

namespace cairn::testing {
namespace {

void ExpectGroupingInvariants(const PoseHierarchy& hierarchy) {
  for (int k = 0; k + 1 < hierarchy.num_levels(); ++k) {
    SCOPED_TRACE("level " + std::to_string(k));
    const PoseGraph& low = hierarchy.level(k);
    const PoseGraph& up = hierarchy.level(k + 1);
    const std::vector<GroupMembership> groups = hierarchy.Groups(k);
    ASSERT_EQ(groups.size(), low.vertices().size());
    std::map<VertexId, VertexId> group_of;
    for (const GroupMembership& m : groups) {
      EXPECT_TRUE(group_of.emplace(m.node, m.group).second)
          << "node " << m.node << " in two groups";
      EXPECT_LE(m.hops_to_representative, hierarchy.options().GroupDistance(k));
    }
    // Every coarse node is a group, with its representative (same id) a member.
    ASSERT_EQ(static_cast<int>(up.vertices().size()), hierarchy.num_nodes(k + 1));
    size_t total = 0;
    for (const Vertex& coarse : up.vertices()) {
      const std::vector<VertexId> members = hierarchy.GroupMembers(k, coarse.id);
      total += members.size();
      ASSERT_FALSE(members.empty());
      EXPECT_NE(std::find(members.begin(), members.end(), coarse.id), members.end())
          << "representative " << coarse.id << " outside its group";
      for (VertexId m : members) EXPECT_EQ(group_of[m], coarse.id);
      // Connected through factors among members.
      std::set<VertexId> inside(members.begin(), members.end());
      std::map<VertexId, std::vector<VertexId>> adjacency;
      for (const Factor& f : low.factors()) {
        if (f.vertices.size() == 2 && inside.count(f.vertices[0]) && inside.count(f.vertices[1])) {
          adjacency[f.vertices[0]].push_back(f.vertices[1]);
          adjacency[f.vertices[1]].push_back(f.vertices[0]);
        }
      }
      std::set<VertexId> seen = {coarse.id};
      std::queue<VertexId> queue;
      queue.push(coarse.id);
      while (!queue.empty()) {
        const VertexId v = queue.front();
        queue.pop();
        for (VertexId w : adjacency[v]) {
          if (seen.insert(w).second) queue.push(w);
        }
      }
      EXPECT_EQ(seen.size(), inside.size()) << "group " << coarse.id << " is not connected";
    }
    EXPECT_EQ(total, low.vertices().size());
    // A coarse edge exactly between groups joined by a factor one level down.
    std::set<std::pair<VertexId, VertexId>> expected, actual;
    for (const Factor& f : low.factors()) {
      if (f.vertices.size() != 2) continue;
      VertexId a = group_of[f.vertices[0]], b = group_of[f.vertices[1]];
      if (a != b) expected.emplace(std::min(a, b), std::max(a, b));
    }
    for (const Factor& f : up.factors()) {
      if (f.vertices.size() != 2) continue;
      actual.emplace(std::min(f.vertices[0], f.vertices[1]),
                     std::max(f.vertices[0], f.vertices[1]));
    }
    EXPECT_EQ(actual, expected);
  }
}

TEST(HierarchyGrouping, BatchBuildKeepsTheInvariants) {
  const PoseGraph graph = SimulatedGraph2(World::kManhattan, 300);
  auto hierarchy = MakeHierarchy(VertexKind::kSE2);
  HierarchyStepStats stats;
  ASSERT_TRUE(hierarchy->Build(graph, &stats).ok());
  EXPECT_EQ(stats.new_vertices, 300);
  EXPECT_EQ(hierarchy->num_levels(), 3);
  EXPECT_LT(hierarchy->num_nodes(1), 300);
  EXPECT_LT(hierarchy->num_nodes(2), hierarchy->num_nodes(1));
  EXPECT_GT(hierarchy->num_nodes(2), 1);
  ExpectGroupingInvariants(*hierarchy);
}

TEST(HierarchyGrouping, OnlineInsertionInShuffledOrderKeepsTheInvariants) {
  const PoseGraph graph = SimulatedGraph2(World::kSphere, 64);
  HierarchyOptions options;
  options.group_distance = {1, 3};
  auto hierarchy = MakeHierarchy(VertexKind::kSE3, options);
  std::vector<VertexId> order = IdsInOrder(graph);
  std::mt19937 rng(5);
  std::shuffle(order.begin(), order.end(), rng);
  ASSERT_TRUE(Replay(graph, order, hierarchy.get()).ok());
  ExpectGroupingInvariants(*hierarchy);
}

TEST(HierarchyGrouping, ChainGroupsAreConsecutiveRuns) {
  // A chain 0-1-...-8 with group distance 2 (levels 0, 1): groups {0,1,2}, {3,4,5}, {6,7,8}.
  HierarchyOptions options;
  options.levels = 2;
  auto hierarchy = MakeHierarchy(VertexKind::kSE2, options);
  for (int i = 0; i < 9; ++i) {
    const double pose[3] = {1.0 * i, 0.0, 0.0};
    ASSERT_TRUE(hierarchy->AddVertex(i, pose).ok());
    if (i > 0) {
      ASSERT_TRUE(hierarchy->AddFactor(Se2Edge(i - 1, i, 1.0, 0.0, 0.0)).ok());
    }
    ASSERT_TRUE(hierarchy->Update(nullptr).ok());
  }
  EXPECT_EQ(hierarchy->GroupMembers(0, 0), (std::vector<VertexId>{0, 1, 2}));
  EXPECT_EQ(hierarchy->GroupMembers(0, 3), (std::vector<VertexId>{3, 4, 5}));
  EXPECT_EQ(hierarchy->GroupMembers(0, 6), (std::vector<VertexId>{6, 7, 8}));
  VertexId ancestor = -1;
  ASSERT_TRUE(hierarchy->AncestorAt(7, 1, &ancestor));
  EXPECT_EQ(ancestor, 6);
  EXPECT_EQ(hierarchy->level(1).factors().size(), 2u);
}

}  // namespace
}  // namespace cairn::testing
