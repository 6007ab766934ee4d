#include "cairn/solvers/consistent_optimization.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <map>
#include <utility>

#include "cairn/core/factor.h"
#include "cairn/solvers/chi_square.h"
#include "cairn/solvers/covariance.h"
#include "cairn/solvers/initial_guess.h"
#include "cairn/solvers/loop_closure_consistency.h"
#include "cairn/solvers/optimizer.h"
#include "solve_start.h"

namespace cairn {
namespace {

// Solves the factors marked in `kept` over `work`'s vertices and writes the estimates back;
// `*subset` is the solved graph of the kept factors, `(*index)[f]` factor f's index in it.
Status SolveKept(const std::vector<bool>& kept, const OptimizerOptions& options, PoseGraph* work,
                 PoseGraph* subset, std::vector<int>* index, OptimizerSummary* run) {
  *subset = PoseGraph(&work->registry());
  index->assign(kept.size(), -1);
  for (const Vertex& vertex : work->vertices()) CAIRN_RETURN_IF_ERROR(subset->AddVertex(vertex));
  for (size_t f = 0; f < kept.size(); ++f) {
    if (!kept[f]) continue;
    (*index)[f] = static_cast<int>(subset->factors().size());
    CAIRN_RETURN_IF_ERROR(subset->AddFactor(work->factors()[f]));
  }
  CAIRN_RETURN_IF_ERROR(Optimize(subset, options, run));
  for (const Vertex& vertex : subset->vertices())
    CAIRN_RETURN_IF_ERROR(work->SetEstimate(vertex.id, vertex.estimate.data()));
  return Status::Ok();
}

// The noise level the residuals show against the one the information claims: chi2 over the
// redundancy (residuals minus the free scalars of the vertices the factors use), the
// a-posteriori variance of unit weight. Below 1
// the files' information is pessimistic (intel's and city10000's are, about 50x).
double VarianceOfUnitWeight(const PoseGraph& graph) {
  double chi2 = 0.0;
  if (!ComputeChi2(graph, &chi2).ok()) return 1.0;
  double redundancy = 0.0;
  std::vector<bool> used(graph.vertices().size(), false);
  for (const Factor& factor : graph.factors()) {
    redundancy += graph.registry().Find(factor.tag)->error_size;
    for (VertexId id : factor.vertices) used[graph.VertexIndex(id)] = true;
  }
  for (size_t v = 0; v < used.size(); ++v) {
    const Vertex& vertex = graph.vertices()[v];
    if (used[v] && !vertex.fixed) redundancy -= graph.VariableTypeOf(vertex).tangent_size;
  }
  return redundancy > 0.0 ? chi2 / redundancy : 1.0;
}

// Each vertex's connected component in `graph` (through factors of two or more vertices).
std::vector<int> ComponentOfVertex(const PoseGraph& graph) {
  std::vector<int> component(graph.vertices().size(), -1);
  const std::vector<std::vector<int>> components = graph.ConnectedComponents();
  for (size_t c = 0; c < components.size(); ++c) {
    for (int v : components[c]) component[v] = static_cast<int>(c);
  }
  int next = static_cast<int>(components.size());
  for (int& c : component) {
    if (c < 0) c = next++;
  }
  return component;
}

// Of the closures not kept that `wanted` accepts, those that join two components of `subset`
// (`component`: ComponentOfVertex's): the only ties between them, which no other factor can
// judge; per pair of components those the check did not reject, or else all.
template <typename Wanted>
std::vector<size_t> OnlyTies(const PoseGraph& subset, const std::vector<int>& component,
                             const std::vector<Factor>& factors, const std::vector<bool>& closure,
                             const std::vector<bool>& kept, const std::vector<bool>& conflicted,
                             const Wanted& wanted) {
  std::map<std::pair<int, int>, std::pair<std::vector<size_t>, std::vector<size_t>>> ties;
  for (size_t f = 0; f < factors.size(); ++f) {
    if (!closure[f] || kept[f] || !wanted(f)) continue;
    const int a = component[subset.VertexIndex(factors[f].vertices[0])];
    const int b = component[subset.VertexIndex(factors[f].vertices[1])];
    if (a == b) continue;
    auto& tie = ties[{std::min(a, b), std::max(a, b)}];
    (conflicted[f] ? tie.second : tie.first).push_back(f);
  }
  std::vector<size_t> chosen;
  for (const auto& [pair, tie] : ties) {
    const std::vector<size_t>& side = tie.first.empty() ? tie.second : tie.first;
    chosen.insert(chosen.end(), side.begin(), side.end());
  }
  std::sort(chosen.begin(), chosen.end());
  return chosen;
}

// Of the closures not kept whose chi2 is above `chi2_scale` times their threshold: those that
// join two components of `subset` (OnlyTies), and of the others not rejected
// by the check the `limit` of lowest chi2 whose distance with the map's uncertainty
// (ComputeFactorGateDistances; `subset`: the kept factors at the current estimates) is within
// `gate_scale` times the map threshold. A failing computation admits no gated one.
std::vector<size_t> AdmittedByTheMap(
    const PoseGraph& subset, const std::vector<Factor>& factors, const std::vector<bool>& closure,
    const std::vector<bool>& kept, const std::vector<bool>& conflicted,
    const std::vector<double>& chi2, const std::vector<double>& threshold,
    const std::vector<double>& map_threshold, double chi2_scale, double gate_scale, int limit) {
  const std::vector<int> component = ComponentOfVertex(subset);
  // Below the threshold the chi2 rule admits a closure already.
  const auto above = [&](size_t f) { return chi2[f] > chi2_scale * threshold[f]; };
  std::vector<size_t> admitted =
      OnlyTies(subset, component, factors, closure, kept, conflicted, above);
  std::vector<std::pair<double, size_t>> candidates;
  for (size_t f = 0; f < factors.size(); ++f) {
    if (!closure[f] || kept[f] || conflicted[f] || !above(f)) continue;
    const int a = component[subset.VertexIndex(factors[f].vertices[0])];
    const int b = component[subset.VertexIndex(factors[f].vertices[1])];
    if (a == b) candidates.emplace_back(chi2[f], f);
  }
  const size_t count = std::min(candidates.size(), static_cast<size_t>(limit));
  std::partial_sort(candidates.begin(), candidates.begin() + count, candidates.end());
  candidates.resize(count);
  std::vector<Factor> gated;
  for (const auto& candidate : candidates) gated.push_back(factors[candidate.second]);
  std::vector<double> distances;
  if (gated.empty() || !ComputeFactorGateDistances(subset, gated, &distances).ok()) return admitted;
  for (size_t c = 0; c < candidates.size(); ++c) {
    const size_t f = candidates[c].second;
    if (distances[c] <= gate_scale * map_threshold[f]) admitted.push_back(f);
  }
  return admitted;
}

// The supported clusters of at most `max_size` closures whose leave-out distance from the map
// of the others (ComputeLeaveOutDistances on `subset`, `index` its factor indices) exceeds
// `scale` times the chi-square quantile of their error size at `probability`: a group of wrong
// closures between two aliased places agrees with itself but not with the map the rest make.
// A group no other factor can judge (infinite distance) is not dropped. A failing computation
// drops none.
std::vector<size_t> InconsistentClusters(const PoseGraph& subset, const std::vector<int>& index,
                                         const std::vector<std::vector<size_t>>& clusters,
                                         int max_size, double probability, double scale) {
  std::vector<std::vector<size_t>> groups;
  std::vector<const std::vector<size_t>*> checked;
  for (const std::vector<size_t>& cluster : clusters) {
    if (static_cast<int>(cluster.size()) > max_size) continue;
    std::vector<size_t> group;
    for (size_t f : cluster) group.push_back(static_cast<size_t>(index[f]));
    groups.push_back(std::move(group));
    checked.push_back(&cluster);
  }
  std::vector<double> distances;
  std::vector<size_t> dropped;
  if (groups.empty() || !ComputeLeaveOutDistances(subset, groups, &distances).ok()) return dropped;
  for (size_t g = 0; g < groups.size(); ++g) {
    int size = 0;
    for (size_t f : groups[g]) size += subset.registry().Find(subset.factors()[f].tag)->error_size;
    // An infinite distance: nothing else determines the group's vertices, so it cannot be
    // judged (and is kept).
    if (std::isfinite(distances[g]) && distances[g] > scale * ChiSquareQuantile(size, probability))
      dropped.insert(dropped.end(), checked[g]->begin(), checked[g]->end());
  }
  return dropped;
}

// The final set is solved again from its chordal guess when it holds more than this many times
// the closures of the last set that was.
constexpr double kRegrowth = 1.25;

}  // namespace

Status ConsistentOptimizationOptions::Validate() const {
  CAIRN_RETURN_IF_ERROR(consistency.Validate());
  CAIRN_RETURN_IF_ERROR(solve.Validate());
  if (!(admit_probability > 0.0 && admit_probability < 1.0))
    return Status::InvalidArgument("consistent optimization: admit_probability must be in (0, 1)");
  if (!(map_probability > 0.0 && map_probability < 1.0))
    return Status::InvalidArgument("consistent optimization: map_probability must be in (0, 1)");
  if (max_cluster_check < 0 || max_cluster_passes < 0) {
    return Status::InvalidArgument(
        "consistent optimization: max_cluster_check and max_cluster_passes must be >= 0");
  }
  if (max_map_checks < 0)
    return Status::InvalidArgument("consistent optimization: max_map_checks must be >= 0");
  if (max_rounds < 0)
    return Status::InvalidArgument("consistent optimization: max_rounds must be >= 0");
  return Status::Ok();
}

Status OptimizeRejectingInconsistent(PoseGraph* graph, const ConsistentOptimizationOptions& options,
                                     ConsistentOptimizationSummary* summary) {
  const auto start = std::chrono::steady_clock::now();
  CAIRN_RETURN_IF_ERROR(internal::StartSolve(*graph, options, summary));
  const std::vector<Factor>& factors = graph->factors();
  CAIRN_RETURN_IF_ERROR(
      CheckLoopClosureConsistency(*graph, options.consistency, &summary->consistency));

  const size_t m = factors.size();
  std::vector<bool> closure(m, false), kept(m, true);
  size_t closures = 0;
  for (size_t f = 0; f < m; ++f) {
    closure[f] = IsCheckedLoopClosure(*graph, factors[f]);
    kept[f] = !closure[f];
    closures += closure[f];
  }
  // The last step's family-wise quantile: tail (1 - admit_probability) / closures.
  const double family_tail =
      (1.0 - options.admit_probability) / static_cast<double>(std::max<size_t>(closures, 1));
  struct Quantiles {
    double admit, family, map;
  };
  std::vector<double> threshold(m, 0.0), family_threshold(m, 0.0), map_threshold(m, 0.0);
  std::map<int, Quantiles> quantiles;  // by error size
  for (size_t f = 0; f < m; ++f) {
    const int size = graph->registry().Find(factors[f].tag)->error_size;
    auto [entry, inserted] = quantiles.try_emplace(size);
    if (inserted) {
      entry->second = {ChiSquareQuantile(size, options.admit_probability),
                       ChiSquareTailQuantile(size, family_tail),
                       ChiSquareQuantile(size, options.map_probability)};
    }
    threshold[f] = entry->second.admit;
    family_threshold[f] = entry->second.family;
    map_threshold[f] = entry->second.map;
  }
  for (size_t f : summary->consistency.supported) kept[f] = true;
  std::vector<bool> conflicted(m, false);  // rejected by the consistency check
  for (size_t f : summary->consistency.rejected) conflicted[f] = true;
  std::vector<double> chi2;
  CAIRN_RETURN_IF_ERROR(ComputeFactorChi2s(*graph, &chi2));
  for (double c : chi2) summary->initial_chi2 += c;

  PoseGraph work = *graph;
  PoseGraph subset(&graph->registry());
  std::vector<int> index;
  OptimizerSummary run;
  if (std::none_of(kept.begin(), kept.end(), [](bool k) { return k; })) {
    return Status::FailedPrecondition(
        "consistent optimization: no odometry (relative poses between consecutive ids), priors "
        "or supported loop closures to judge the loop closures against");
  }
  // Solves after the first start from the last result.
  OptimizerOptions warm = options.solve;
  warm.initial_guess = InitialGuess::kEstimates;
  CAIRN_RETURN_IF_ERROR(SolveKept(kept, options.solve, &work, &subset, &index, &run));
  summary->iterations += run.iterations;
  size_t chordal_closures = summary->consistency.supported.size();  // at the last chordal start
  if (options.pairwise_only) {
    // The closures that alone tie two parts of the supported map are kept (nothing can judge
    // them), and the whole solved once more.
    const std::vector<size_t> ties = OnlyTies(subset, ComponentOfVertex(subset), factors, closure,
                                              kept, conflicted, [](size_t) { return true; });
    if (!ties.empty()) {
      for (size_t f : ties) kept[f] = true;
      CAIRN_RETURN_IF_ERROR(SolveKept(kept, warm, &work, &subset, &index, &run));
      summary->iterations += run.iterations;
      ++summary->rounds;
    }
  }
  // Clusters that disagree with the map the others make are left out, and the rest solved
  // again from options.solve's guess (the first map went through the wrong clusters' pull).
  std::vector<std::vector<size_t>> clusters = summary->consistency.clusters;
  const int cluster_passes = options.pairwise_only ? 0 : options.max_cluster_passes;
  for (int pass = 0; pass < cluster_passes; ++pass) {
    const std::vector<size_t> dropped =
        InconsistentClusters(subset, index, clusters, options.max_cluster_check,
                             options.map_probability, VarianceOfUnitWeight(subset));
    if (dropped.empty()) break;
    for (size_t f : dropped) {
      kept[f] = false;
      conflicted[f] = true;
    }
    clusters.erase(std::remove_if(clusters.begin(), clusters.end(),
                                  [&](const std::vector<size_t>& c) { return !kept[c[0]]; }),
                   clusters.end());
    work = *graph;
    CAIRN_RETURN_IF_ERROR(SolveKept(kept, options.solve, &work, &subset, &index, &run));
    summary->iterations += run.iterations;
    summary->dropped_clusters_closures += dropped.size();
    chordal_closures -= dropped.size();
  }
  bool stable = options.pairwise_only;
  int map_checks = 0;
  bool gated_whole = false;  // the last round gated every closure left out (at the final map)
  CAIRN_RETURN_IF_ERROR(ComputeFactorChi2s(work, &chi2));
  while (!stable) {
    // Thresholds at the noise level the kept factors show: the gate's both ways, the chi2
    // rule's only up (it must not drop what the files' own information allows).
    const double unit_variance = VarianceOfUnitWeight(subset);
    const double chi2_scale = std::max(1.0, unit_variance);
    std::vector<size_t> flips;
    for (size_t f = 0; f < m; ++f) {
      if (closure[f] && kept[f] != (chi2[f] <= chi2_scale * threshold[f])) flips.push_back(f);
    }
    // In the first round and once the chi2 rounds are stable, also the closures the map's
    // uncertainty explains; the second time the map is whole, and the closures the check
    // rejected are gated too.
    gated_whole = false;
    if (map_checks < 2 && (map_checks == 0 || flips.empty())) {
      ++map_checks;
      gated_whole = map_checks == 2;
      const std::vector<bool> none(m, false);
      const std::vector<size_t> gated = AdmittedByTheMap(
          subset, factors, closure, kept, map_checks == 1 ? conflicted : none, chi2, threshold,
          map_threshold, chi2_scale, unit_variance, options.max_map_checks);
      flips.insert(flips.end(), gated.begin(), gated.end());
    }
    std::sort(flips.begin(), flips.end());
    flips.erase(std::unique(flips.begin(), flips.end()), flips.end());
    stable = flips.empty();
    if (stable || summary->rounds == options.max_rounds) break;
    for (size_t f : flips) kept[f] = !kept[f];
    ++summary->rounds;
    CAIRN_RETURN_IF_ERROR(SolveKept(kept, warm, &work, &subset, &index, &run));
    summary->iterations += run.iterations;
    CAIRN_RETURN_IF_ERROR(ComputeFactorChi2s(work, &chi2));
  }
  // A set that grew far beyond the one last solved from its chordal guess was solved from
  // states without much of it: its own chordal start may find a lower minimum (MIT's, whose
  // closures none supports, does), and is kept when it does.
  const auto kept_closures = [&]() {
    size_t count = 0;
    for (size_t f = 0; f < m; ++f) count += closure[f] && kept[f];
    return count;
  };
  if (!options.pairwise_only && kept_closures() > kRegrowth * chordal_closures) {
    PoseGraph fresh = *graph;
    PoseGraph fresh_subset(&graph->registry());
    std::vector<int> fresh_index;
    OptimizerOptions chordal = options.solve;
    chordal.initial_guess = InitialGuess::kChordal;
    OptimizerSummary fresh_run;
    // Only a second chance: where it fails (e.g. a chordal guess cannot start on landmarks) the
    // result of the last solve stands.
    if (SolveKept(kept, chordal, &fresh, &fresh_subset, &fresh_index, &fresh_run).ok()) {
      summary->iterations += fresh_run.iterations;
      double current = 0.0;
      CAIRN_RETURN_IF_ERROR(ComputeChi2(subset, &current));
      if (fresh_run.final_chi2 < current) {
        work = std::move(fresh);
        gated_whole = false;
        subset = std::move(fresh_subset);
        index = std::move(fresh_index);
        run = fresh_run;
        CAIRN_RETURN_IF_ERROR(ComputeFactorChi2s(work, &chi2));
      }
    }
  }
  // Last, the family-wise verdict (step 6): the closures left out whose chi2 at the result is
  // below the quantile of tail (1 - admit_probability) / closures are taken back and the set
  // solved again from the result; when none is, once, those the map's uncertainty explains
  // (step 4's gate, every closure judged); until nothing changes (at most max_rounds solves).
  // A closure taken back is not judged again. The gate is not repeated at the map step 5's last
  // round gated whole: the closures left out are then those it judged, at the same map.
  bool gated = false, settled = options.pairwise_only;
  bool map_gated = stable && gated_whole;  // the current map's closures left out were gated
  for (int pass = 0; !settled; ++pass) {
    const double unit_variance = VarianceOfUnitWeight(subset);
    const double chi2_scale = std::max(1.0, unit_variance);
    std::vector<size_t> readmitted;
    for (size_t f = 0; f < m; ++f) {
      if (closure[f] && !kept[f] && chi2[f] <= chi2_scale * family_threshold[f])
        readmitted.push_back(f);
    }
    if (readmitted.empty() && !gated && !map_gated) {
      gated = true;
      readmitted = AdmittedByTheMap(subset, factors, closure, kept, std::vector<bool>(m, false),
                                    chi2, family_threshold, map_threshold, chi2_scale,
                                    unit_variance, options.max_map_checks);
    }
    settled = readmitted.empty();
    if (settled || pass == options.max_rounds) break;  // unsettled: not converged
    for (size_t f : readmitted) kept[f] = true;
    map_gated = false;
    ++summary->rounds;
    CAIRN_RETURN_IF_ERROR(SolveKept(kept, warm, &work, &subset, &index, &run));
    summary->iterations += run.iterations;
    CAIRN_RETURN_IF_ERROR(ComputeFactorChi2s(work, &chi2));
  }
  summary->converged = run.converged && stable && settled;
  summary->termination = summary->converged ? "CONVERGENCE" : "NO_CONVERGENCE";
  for (const Vertex& vertex : work.vertices())
    CAIRN_RETURN_IF_ERROR(graph->SetEstimate(vertex.id, vertex.estimate.data()));
  for (size_t f = 0; f < m; ++f) {
    summary->final_chi2 += chi2[f];
    if (kept[f]) summary->kept_chi2 += chi2[f];
    if (closure[f]) (kept[f] ? summary->kept : summary->rejected).push_back(f);
  }
  summary->components = run.components;
  summary->solve_seconds = summary->total_seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return Status::Ok();
}

}  // namespace cairn
