#ifndef CAIRN_TESTS_HIERARCHY_HIERARCHY_TEST_UTIL_H_
#define CAIRN_TESTS_HIERARCHY_HIERARCHY_TEST_UTIL_H_

#include <functional>
#include <memory>
#include <vector>

#include "cairn/core/pose_graph.h"
#include "cairn/factors/relative_pose_se2.h"
#include "cairn/hierarchy/hierarchy.h"
#include "cairn/toolkit/simulation.h"
#include "simulation_test_util.h"

namespace cairn::testing {

// A hierarchy over the built-in registry; fails the test on error.
inline std::unique_ptr<PoseHierarchy> MakeHierarchy(VertexKind kind,
                                                    const HierarchyOptions& options = {}) {
  std::unique_ptr<PoseHierarchy> hierarchy;
  const Status status = PoseHierarchy::Create(options, kind, &BuiltinRegistry(), &hierarchy);
  EXPECT_TRUE(status.ok()) << status.ToString();
  return hierarchy;
}

// A simulated graph (manhattan: SE2 with loops; sphere: SE3).
inline PoseGraph SimulatedGraph2(World world, int poses, uint32_t seed = 3) {
  SimulationOptions options;
  options.world = world;
  options.pose_count = poses;
  options.seed = seed;
  return Simulated(options);
}

// An EDGE_SE2 factor a -> b measuring (x, y, theta) with a diagonal information.
inline Factor Se2Edge(VertexId a, VertexId b, double x, double y, double theta,
                      double info_t = 100.0, double info_r = 1000.0) {
  Factor factor;
  factor.tag = kRelativePoseSE2Tag;
  factor.vertices = {a, b};
  factor.measurement = {x, y, theta};
  factor.information = Eigen::Vector3d(info_t, info_t, info_r).asDiagonal();
  return factor;
}

// Replays `graph` into `hierarchy` online: vertices in the order of `order` (ids), each followed
// by its factors whose other vertices are already in, then Update (whose stats go to
// `after_update`, when given).
inline Status Replay(const PoseGraph& graph, const std::vector<VertexId>& order,
                     PoseHierarchy* hierarchy,
                     const std::function<void(const HierarchyStepStats&)>& after_update = nullptr) {
  std::vector<char> in(graph.vertices().size(), 0);
  std::vector<std::vector<int>> factors_of(graph.vertices().size());
  for (size_t f = 0; f < graph.factors().size(); ++f) {
    for (VertexId id : graph.factors()[f].vertices)
      factors_of[graph.VertexIndex(id)].push_back(static_cast<int>(f));
  }
  std::vector<char> added(graph.factors().size(), 0);
  for (VertexId id : order) {
    const int index = graph.VertexIndex(id);
    CAIRN_RETURN_IF_ERROR(hierarchy->AddVertex(id, graph.vertices()[index].estimate.data()));
    in[index] = 1;
    for (int f : factors_of[index]) {
      bool ready = !added[f];
      for (VertexId v : graph.factors()[f].vertices) ready = ready && in[graph.VertexIndex(v)];
      if (!ready) continue;
      added[f] = 1;
      CAIRN_RETURN_IF_ERROR(hierarchy->AddFactor(graph.factors()[f]));
    }
    HierarchyStepStats stats;
    CAIRN_RETURN_IF_ERROR(hierarchy->Update(&stats));
    if (after_update) after_update(stats);
  }
  return Status::Ok();
}

inline std::vector<VertexId> IdsInOrder(const PoseGraph& graph) {
  std::vector<VertexId> ids;
  for (const Vertex& v : graph.vertices()) ids.push_back(v.id);
  std::sort(ids.begin(), ids.end());
  return ids;
}

}  // namespace cairn::testing

#endif  // CAIRN_TESTS_HIERARCHY_HIERARCHY_TEST_UTIL_H_
