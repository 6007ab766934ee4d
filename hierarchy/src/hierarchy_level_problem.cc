#include "hierarchy_impl.h"

#include <algorithm>
#include <limits>
#include <memory>
#include <vector>

#include <glog/logging.h>

#include "cairn/core/vertex.h"
#include "cairn/solvers/gauge.h"
#include "cairn/solvers/incremental_optimizer.h"

namespace cairn {

internal::LocalProblem PoseHierarchy::Impl::LevelProblem(int k) {
  Level& level = levels[k];
  internal::LocalProblem problem;
  problem.kind = kind;
  GaugeInput gauge_input;
  for (Node& node : level.nodes) {
    problem.poses.push_back(node.pose.data());
    gauge_input.nodes.push_back({node.id, node.fixed, kind == VertexKind::kSE2 ? 2 : 3});
  }
  for (const Edge& edge : level.edges) {
    internal::LocalFactor local;
    local.cost = edge.cost.get();
    local.loss = edge.loss.get();
    local.variables = edge.nodes;
    problem.factors.push_back(local);
    if (edge.nodes.size() >= 2) gauge_input.links.push_back(edge.nodes);
    if (edge.absolute) gauge_input.absolutes.push_back({edge.nodes[0], edge.position_only});
  }
  // cairn's gauge rule (gauge.h). A local problem holds whole nodes only, so a component whose
  // rule holds just the gauge node's rotation (too few position priors) holds the whole node.
  const GaugeChoice gauge = ChooseGauge(gauge_input);
  problem.held.assign(level.nodes.size(), 0);
  for (size_t i = 0; i < level.nodes.size(); ++i)
    problem.held[i] = gauge.hold[i] != GaugeHold::kNothing;
  return problem;
}

const internal::LocalProblem& PoseHierarchy::Impl::TopProblem() {
  Level& level = levels[top()];
  if (top_problem_structure != level.structure) {
    top_problem = LevelProblem(top());
    top_problem_structure = level.structure;
  } else {
    // Recomputed coarse edges get new cost and loss objects (the old ones are freed).
    for (size_t e = 0; e < level.edges.size(); ++e) {
      top_problem.factors[e].cost = level.edges[e].cost.get();
      top_problem.factors[e].loss = level.edges[e].loss.get();
    }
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
  const Status status = internal::GaussNewton(problem, iterations, tolerance, &result, &top_cache,
                                              level.structure, &level.edge_chi2);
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

void PoseHierarchy::Impl::ResetTopEngine() {
  top_engine.reset();
  top_engine_keys.clear();
  top_engine_factors.clear();
  top_engine_nodes = 0;
  top_recomputed.clear();
  top_engine_settled = true;
}

Status PoseHierarchy::Impl::SyncTopEngine(bool* changed) {
  Level& level = levels[top()];
  if (top_engine == nullptr) {
    ResetTopEngine();
    IncrementalOptions engine_options;
    // A coarse top level summarizes level 0 with errors beyond such steps; a one-level
    // hierarchy's top is level 0 itself and relinearizes as the exact API does.
    if (top() > 0) engine_options.relinearize_threshold = options.top_level_relinearize_threshold;
    top_engine = std::make_unique<IncrementalOptimizer>(registry, engine_options);
  }
  *changed = top_engine_nodes < static_cast<int>(level.nodes.size());
  const char* tag = VertexKindTag(kind);
  for (; top_engine_nodes < static_cast<int>(level.nodes.size()); ++top_engine_nodes) {
    const Node& node = level.nodes[top_engine_nodes];
    CAIRN_RETURN_IF_ERROR(top_engine->AddVertex(node.id, tag, node.pose.data(), node.fixed));
  }
  // A recomputed coarse factor replaces its old one: the new one added before the old one goes,
  // so a node is never left without factors (which the engine would answer with a refresh).
  // New factors are those past the keys' end; a factor the engine refused (key -1) is offered
  // again when it is recomputed. One that moved no more than coarse_factor_change from the
  // engine's copy is left as it is there.
  std::sort(top_recomputed.begin(), top_recomputed.end());
  top_recomputed.erase(std::unique(top_recomputed.begin(), top_recomputed.end()),
                       top_recomputed.end());
  std::vector<int64_t> replaced;
  std::vector<int> to_add;
  for (int e : top_recomputed) {
    if (e >= static_cast<int>(top_engine_keys.size())) continue;  // new: below
    if (top_engine_keys[e] >= 0 &&
        !MovedBeyondChangeThreshold(top_engine_factors[e], level.edges[e].factor)) {
      continue;
    }
    if (top_engine_keys[e] >= 0) replaced.push_back(top_engine_keys[e]);
    top_engine_keys[e] = -1;
    to_add.push_back(e);
  }
  top_recomputed.clear();
  for (int e = static_cast<int>(top_engine_keys.size()); e < static_cast<int>(level.edges.size());
       ++e) {
    to_add.push_back(e);
  }
  top_engine_keys.resize(level.edges.size(), -1);
  top_engine_factors.resize(level.edges.size());
  for (int e : to_add) {
    const Status status = top_engine->AddFactor(level.edges[e].factor, &top_engine_keys[e]);
    if (!status.ok()) {  // as LevelGraph does: the level goes on without it
      VLOG(1) << "top level: coarse factor " << e << " left out: " << status.message();
      continue;
    }
    top_engine_factors[e] = level.edges[e].factor;
    *changed = true;
  }
  for (int64_t key : replaced) {
    CAIRN_RETURN_IF_ERROR(top_engine->RemoveFactor(key));
    *changed = true;
  }
  return Status::Ok();
}

Status PoseHierarchy::Impl::UpdateTopIncrementally(int iterations, HierarchyStepStats* stats) {
  Level& level = levels[top()];
  stats->top_level_chi2 = std::numeric_limits<double>::quiet_NaN();
  bool changed = false;
  if (Status status = SyncTopEngine(&changed); !status.ok()) {
    ResetTopEngine();  // the next Update builds it again from the level
    return status.WithPrefix("top level");
  }
  // Nothing new at the top and the last Update converged: the engine holds its fixed point.
  if (iterations == 0 || level.edges.empty() || (!changed && top_engine_settled))
    return Status::Ok();
  UpdateBudget budget;
  budget.max_iterations = iterations;
  UpdateSummary summary;
  const Status status = top_engine->Update(budget, &summary);
  top_engine_settled = status.ok() && summary.converged();
  if (!status.ok()) return status.WithPrefix("top level");
  // The engine holds the top nodes in the level's order; a lookup only where they differ.
  const int ambient = AmbientSize(kind);
  int next = 0;
  CAIRN_RETURN_IF_ERROR(top_engine->VisitEstimates([&](VertexId id, const double* estimate) {
    int index = next++;
    if (index >= static_cast<int>(level.nodes.size()) || level.nodes[index].id != id) {
      const auto it = level.index.find(id);
      if (it == level.index.end()) return;  // not a top node (the engine holds only those)
      index = it->second;
    }
    std::copy(estimate, estimate + ambient, level.nodes[index].pose.data());
  }));
  level.all_chi2_stale = true;
  stats->top_level_optimized = true;
  stats->top_level_iterations += summary.iterations;
  ++version;
  return Status::Ok();
}

}  // namespace cairn
