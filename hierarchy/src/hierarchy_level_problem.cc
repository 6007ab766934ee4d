#include "hierarchy_impl.h"

#include <numeric>
#include <set>
#include <vector>

namespace cairn {

internal::LocalProblem PoseHierarchy::Impl::LevelProblem(int k) {
  Level& level = levels[k];
  const int n = static_cast<int>(level.nodes.size());
  std::vector<int> parent(n);
  std::iota(parent.begin(), parent.end(), 0);
  auto find = [&](int x) {
    while (parent[x] != x) x = parent[x] = parent[parent[x]];
    return x;
  };
  internal::LocalProblem problem;
  problem.kind = kind;
  problem.held.assign(n, 0);
  for (Node& node : level.nodes) problem.poses.push_back(node.pose.data());
  for (const Edge& edge : level.edges) {
    internal::LocalFactor local;
    local.cost = edge.cost.get();
    local.variables = edge.nodes;
    problem.factors.push_back(local);
    for (size_t i = 1; i < edge.nodes.size(); ++i) parent[find(edge.nodes[i])] = find(edge.nodes[0]);
  }
  std::vector<char> anchored(n, 0);
  std::vector<std::set<int>> position_vertices(n);
  for (const Edge& edge : level.edges) {
    if (!edge.absolute) continue;
    const int root = find(edge.nodes[0]);
    if (edge.position_only) {
      position_vertices[root].insert(edge.nodes[0]);
    } else {
      anchored[root] = 1;
    }
  }
  const size_t needed = kind == VertexKind::kSE2 ? 2 : 3;
  std::vector<int> gauge(n, -1);
  for (int i = 0; i < n; ++i) {
    const int root = find(i);
    if (level.nodes[i].fixed) {
      problem.held[i] = 1;
      anchored[root] = 1;
    }
    if (position_vertices[root].size() >= needed) anchored[root] = 1;
  }
  for (int i = 0; i < n; ++i) {
    const int root = find(i);
    if (anchored[root]) continue;
    if (gauge[root] < 0 || level.nodes[i].id < level.nodes[gauge[root]].id) gauge[root] = i;
  }
  for (int i = 0; i < n; ++i) {
    if (gauge[i] >= 0) problem.held[gauge[i]] = 1;
  }
  return problem;
}

const internal::LocalProblem& PoseHierarchy::Impl::TopProblem() {
  Level& level = levels[top()];
  if (top_problem_structure != level.structure) {
    top_problem = LevelProblem(top());
    top_problem_structure = level.structure;
  } else {
    for (size_t e = 0; e < level.edges.size(); ++e) top_problem.factors[e].cost = level.edges[e].cost.get();
  }
  return top_problem;
}

double PoseHierarchy::Impl::TopChi2(const internal::LocalProblem& problem) {
  Level& level = levels[top()];
  const size_t edges = level.edges.size();
  if (level.all_chi2_stale) {
    level.edge_chi2_stale.assign(edges, 1);
    level.all_chi2_stale = false;
  }
  level.edge_chi2.resize(edges, 0.0);
  level.edge_chi2_stale.resize(edges, 1);
  double chi2 = 0.0;
  for (size_t e = 0; e < edges; ++e) {
    if (level.edge_chi2_stale[e]) {
      level.edge_chi2[e] = internal::LocalFactorChi2(problem, static_cast<int>(e));
      level.edge_chi2_stale[e] = 0;
    }
    chi2 += level.edge_chi2[e];
  }
  return chi2;
}

Status PoseHierarchy::Impl::OptimizeTop(int iterations, double tolerance, bool force,
                                        HierarchyStepStats* stats) {
  const internal::LocalProblem& problem = TopProblem();
  const double chi2 = TopChi2(problem);
  const bool rose = chi2 > top_chi2 * (1.0 + 1e-9) + 1e-12;
  top_chi2 = chi2;
  if (!(force || rose) || iterations == 0) {
    stats->top_level_chi2 = chi2;
    return Status::Ok();
  }
  Level& level = levels[top()];
  internal::GaussNewtonResult result;
  const Status status = internal::GaussNewton(problem, iterations, tolerance, &result,
                                              &top_cache, level.structure, &level.edge_chi2);
  if (!status.ok()) {
    level.all_chi2_stale = true;
    return status.WithPrefix("top level");
  }
  level.edge_chi2_stale.assign(level.edges.size(), 0);
  stats->top_level_optimized = true;
  stats->top_level_iterations += result.iterations;
  top_chi2 = result.final_chi2;
  stats->top_level_chi2 = top_chi2;
  ++version;
  return Status::Ok();
}

}  // namespace cairn
