// cairn_bench_analysis: the graph-structure analysis measured (docs/benchmarks.md, "Graph-
// structure analysis"). In one process:
//   1. every dataset of --data_dir at its optimum (cairn::Optimize; MIT and the TORO spheres
//      start from the chordal initialization): V, E, T-optimality, tree-connectivity, the
//      D-optimality approximation with its bounds, the exact log det of the FIM (Ceres'
//      Jacobian), the approximation's relative gap, and seconds per metric;
//   2. anchor selection k = 1..--max_anchors on --anchor_datasets (intel, city10000): objective
//      and seconds per k for the greedy with rank-1 updates, and the greedy refactorizing per
//      candidate on the same graph (capped at --naive_max_seconds) for the speed ratio;
//   3. greedy against exhaustive search on small simulated graphs;
//   4. ATE (against ground truth, simulated) with k anchors as pose or position priors chosen
//      by the greedy, evenly spaced along the trajectory, or at random;
//   5. Spearman rank correlation between the information-gain ranking of candidate loop
//      closures and the exact change of log det FIM, on simulated graphs.
//
//   cairn_bench_analysis --data_dir=../shared/datasets [--datasets=intel,city10000] [--json=PATH]
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <numeric>
#include <random>
#include <string>
#include <vector>

#include <gflags/gflags.h>

#include "benchmarks/graph_ate.h"
#include "cairn/analysis/anchor_selection.h"
#include "cairn/analysis/edge_weights.h"
#include "cairn/analysis/fisher_information.h"
#include "cairn/analysis/information_gain.h"
#include "cairn/analysis/tree_connectivity.h"
#include "cairn/analysis/weighted_laplacian.h"
#include "cairn/cli/datasets.h"
#include "cairn/cli/failure.h"
#include "cairn/cli/json_output.h"
#include "cairn/cli/list_flags.h"
#include "cairn/cli/markdown_table.h"
#include "cairn/cli/peak_memory.h"
#include "cairn/cli/startup.h"
#include "cairn/cli/timers.h"
#include "cairn/core/graph_io.h"
#include "cairn/factors/builtin_factors.h"
#include "cairn/solvers/chordal_initialization.h"
#include "cairn/solvers/optimizer.h"
#include "cairn/toolkit/simulation.h"

DEFINE_string(data_dir, "../shared/datasets", "directory of the datasets");
DEFINE_string(datasets, "", "comma-separated dataset names (default: every file in --data_dir)");
DEFINE_string(anchor_datasets, "intel,city10000", "datasets for the anchor-selection table");
DEFINE_int32(max_anchors, 20, "anchor selection: k = 1..this");
DEFINE_double(naive_max_seconds, 60.0,
              "budget of the refactorizing greedy per dataset (stops after the pick past it)");
DEFINE_int32(ate_seeds, 3, "simulations per world in the ATE table");
DEFINE_int32(random_draws, 3, "random anchor sets per simulation in the ATE table");
DEFINE_int32(candidates, 40,
             "candidate loop closures per simulated graph in the rank-correlation table");
DEFINE_bool(skip_datasets, false, "skip sections 1 and 2");
DEFINE_string(json, "", "write every row as JSON to this path");

namespace {

using cairn::Status;
using cairn::cli::Json;

Json json_rows = Json::array();
// Whether every solve since the previous row converged: the solves behind the next row, as each
// table computes a row's numbers and then adds it.
bool solves_converged = true;

void Row(const std::string& table, Json row) {
  row["table"] = table;
  row["converged"] = solves_converged;
  solves_converged = true;
  json_rows.push_back(std::move(row));
}

// cairn::Optimize, its convergence noted for the next row.
Status SolveAndNote(cairn::PoseGraph* graph, const cairn::OptimizerOptions& options,
                    cairn::OptimizerSummary* summary) {
  CAIRN_RETURN_IF_ERROR(cairn::Optimize(graph, options, summary));
  solves_converged = solves_converged && summary->converged;
  return Status::Ok();
}

bool NeedsChordal(const std::string& name) {
  return name == "MIT" || name == "sphere_mednoise" || name == "sphere_smallnoise";
}

// The median of the edges' `weight` (translation or rotation): the default anchor prior weight.
double MedianEdgeWeight(const cairn::GraphStructure& s, double cairn::WeightedEdge::*weight) {
  std::vector<double> values;
  for (const cairn::WeightedEdge& edge : s.edges) values.push_back(edge.*weight);
  std::nth_element(values.begin(), values.begin() + values.size() / 2, values.end());
  return values[values.size() / 2];
}

// ---------------------------------------------------------------------------------------------
// 1 and 2: datasets.

Status DatasetRow(const cairn::cli::DatasetFile& file, cairn::PoseGraph* graph) {
  CAIRN_RETURN_IF_ERROR(
      cairn::ReadGraph(file.path, cairn::GraphFormat::kAuto, cairn::ReadOptions(), graph, nullptr));
  cairn::cli::WallTimer timer;
  if (NeedsChordal(file.name)) CAIRN_RETURN_IF_ERROR(cairn::InitializeChordal(graph));
  cairn::OptimizerOptions options = cairn::OptimizerOptions::FromEstimates();
  options.max_iterations = 200;
  cairn::OptimizerSummary summary;
  CAIRN_RETURN_IF_ERROR(SolveAndNote(graph, options, &summary));
  const double optimize_seconds = timer.Seconds();

  timer.Restart();
  cairn::GraphStructure structure;
  CAIRN_RETURN_IF_ERROR(
      cairn::BuildGraphStructure(*graph, cairn::WeightRule::kGeometricMean, &structure));
  const double structure_seconds = timer.Seconds();
  timer.Restart();
  double t_opt = 0.0;
  CAIRN_RETURN_IF_ERROR(cairn::ComputeTOptimality(structure, &t_opt));
  const double t_seconds = timer.Seconds();
  timer.Restart();
  cairn::TreeConnectivity tc;
  CAIRN_RETURN_IF_ERROR(cairn::ComputeTreeConnectivity(structure, &tc));
  const double tc_seconds = timer.Seconds();
  timer.Restart();
  cairn::DOptimality d;
  CAIRN_RETURN_IF_ERROR(cairn::ComputeDOptimality(*graph, cairn::WeightRule::kGeometricMean, &d));
  const double d_seconds = timer.Seconds();
  timer.Restart();
  double exact = 0.0;
  int dim = 0;
  CAIRN_RETURN_IF_ERROR(cairn::ComputeExactFisherLogDeterminant(*graph, &exact, &dim));
  const double exact_seconds = timer.Seconds();
  const double gap = (d.approximation - exact) / std::abs(exact);
  std::printf(
      "| %s | %s | %d | %zu | %.4g | %.6g | %.6g | %.6g | %.6g | %.6g | %.6g | %.6g | %+.2e | %s | "
      "%.3f | %.4f | %.4f | %.4f | %.3f | %.3f | %.1f |\n",
      file.name.c_str(), cairn::VertexKindName(structure.kind), structure.vertex_count(),
      structure.edges.size(), t_opt, tc.unweighted, tc.translation, tc.rotation, d.lower,
      d.approximation, d.upper, exact, gap, d.lower <= exact && exact <= d.upper ? "yes" : "no",
      summary.final_chi2 > 0 ? summary.final_chi2 : 0.0, t_seconds + structure_seconds, tc_seconds,
      d_seconds, exact_seconds, optimize_seconds, cairn::cli::PeakRssMegabytes());
  Row("datasets", {{"dataset", file.name},
                   {"kind", cairn::VertexKindName(structure.kind)},
                   {"vertices", structure.vertex_count()},
                   {"edges", structure.edges.size()},
                   {"final_chi2", summary.final_chi2},
                   {"t_optimality", t_opt},
                   {"tree_connectivity", tc.unweighted},
                   {"tree_connectivity_translation", tc.translation},
                   {"tree_connectivity_rotation", tc.rotation},
                   {"d_opt_lower", d.lower},
                   {"d_opt_approx", d.approximation},
                   {"d_opt_upper", d.upper},
                   {"d_opt_exact", exact},
                   {"fim_dimension", dim},
                   {"relative_gap", gap},
                   {"seconds_structure", structure_seconds},
                   {"seconds_t_optimality", t_seconds},
                   {"seconds_tree_connectivity", tc_seconds},
                   {"seconds_d_opt", d_seconds},
                   {"seconds_exact", exact_seconds},
                   {"seconds_optimize", optimize_seconds}});
  return Status::Ok();
}

Status AnchorTable(const std::string& name, const cairn::PoseGraph& graph) {
  cairn::GraphStructure s;
  CAIRN_RETURN_IF_ERROR(cairn::BuildGraphStructure(graph, cairn::WeightRule::kGeometricMean, &s));
  cairn::AnchorOptions options;
  options.count = FLAGS_max_anchors;
  options.translation_weight = MedianEdgeWeight(s, &cairn::WeightedEdge::translation);
  options.rotation_weight = MedianEdgeWeight(s, &cairn::WeightedEdge::rotation);
  cairn::AnchorSelection greedy, naive;
  CAIRN_RETURN_IF_ERROR(cairn::SelectAnchors(s, options, cairn::AnchorMethod::kGreedy, &greedy));
  options.max_seconds = FLAGS_naive_max_seconds;
  CAIRN_RETURN_IF_ERROR(
      cairn::SelectAnchors(s, options, cairn::AnchorMethod::kGreedyRefactorize, &naive));
  std::printf(
      "\n"
      "%s: %d vertices, anchor weights %.4g / %.4g (median edge weights), f({}) = %.6g; updating "
      "greedy "
      "greedy %lld gain evaluations, refactorizing greedy %lld evaluations (%lld factorizations) "
      "for %zu picks\n\n",
      name.c_str(), s.vertex_count(), options.translation_weight, options.rotation_weight,
      greedy.initial_objective, greedy.gain_evaluations, naive.gain_evaluations,
      naive.factorizations, naive.picks.size());
  cairn::cli::PrintMarkdownHeader({"k", "vertex", "objective", "updating s (cumulative)",
                                   "refactorize objective", "refactorize s", "ratio"});
  for (size_t k = 0; k < greedy.picks.size(); ++k) {
    const cairn::AnchorPick& p = greedy.picks[k];
    Json row = {{"dataset", name},
                {"k", k + 1},
                {"vertex", p.id},
                {"objective", p.objective},
                {"greedy_seconds", p.seconds}};
    if (k < naive.picks.size()) {
      const cairn::AnchorPick& q = naive.picks[k];
      std::printf("| %zu | %lld | %.8g | %.4f | %.8g | %.3f | %.0f |\n", k + 1,
                  static_cast<long long>(p.id), p.objective, p.seconds, q.objective, q.seconds,
                  q.seconds / p.seconds);
      row.update({{"naive_vertex", q.id},
                  {"naive_objective", q.objective},
                  {"naive_seconds", q.seconds},
                  {"ratio", q.seconds / p.seconds}});
    } else {
      std::printf("| %zu | %lld | %.8g | %.4f | - | - | - |\n", k + 1, static_cast<long long>(p.id),
                  p.objective, p.seconds);
    }
    Row("anchors", row);
  }
  return Status::Ok();
}

// ---------------------------------------------------------------------------------------------
// 3: exhaustive.

Status Simulated(cairn::World world, int poses, double loop_probability, uint32_t seed,
                 const cairn::FactorRegistry& registry, cairn::PoseGraph* graph,
                 cairn::SimulatedGraph* truth) {
  cairn::SimulationOptions options;
  options.world = world;
  options.pose_count = poses;
  options.loop_probability = loop_probability;
  options.seed = seed;
  *graph = cairn::PoseGraph(&registry);
  return cairn::Simulate(options, graph, truth);
}

// A simulated graph of the exhaustive and ATE tables: world, poses, loop-closure probability.
struct Case {
  cairn::World world;
  int poses;
  double loops;
};

Status ExhaustiveTable(const cairn::FactorRegistry& registry) {
  std::printf("\n");
  cairn::cli::PrintMarkdownHeader({"world", "V", "E", "k", "greedy f - f({})",
                                   "exhaustive f - f({})", "greedy / best", "same set", "greedy s",
                                   "exhaustive s"});
  for (const Case& c :
       {Case{cairn::World::kManhattan, 24, 0.5}, Case{cairn::World::kCorridor, 24, 0.0},
        Case{cairn::World::kSphere, 25, 0.5}, Case{cairn::World::kGrid3d, 24, 1.0}}) {
    for (uint32_t seed = 1; seed <= 2; ++seed) {
      cairn::PoseGraph graph(&registry);
      cairn::SimulatedGraph truth;
      CAIRN_RETURN_IF_ERROR(Simulated(c.world, c.poses, c.loops, seed, registry, &graph, &truth));
      cairn::GraphStructure s;
      CAIRN_RETURN_IF_ERROR(
          cairn::BuildGraphStructure(graph, cairn::WeightRule::kGeometricMean, &s));
      for (int k = 1; k <= 4; ++k) {
        cairn::AnchorOptions options;
        options.count = k;
        options.translation_weight = s.edges[0].translation;
        options.rotation_weight = s.edges[0].rotation;
        cairn::AnchorSelection greedy, best;
        CAIRN_RETURN_IF_ERROR(
            cairn::SelectAnchors(s, options, cairn::AnchorMethod::kGreedy, &greedy));
        CAIRN_RETURN_IF_ERROR(
            cairn::SelectAnchors(s, options, cairn::AnchorMethod::kExhaustive, &best));
        std::vector<int> a, b;
        for (const auto& p : greedy.picks) a.push_back(p.index);
        for (const auto& p : best.picks) b.push_back(p.index);
        std::sort(a.begin(), a.end());
        const double g = greedy.picks.back().objective - greedy.initial_objective;
        const double e = best.picks.back().objective - best.initial_objective;
        std::printf("| %s (seed %u) | %d | %zu | %d | %.6f | %.6f | %.6f | %s | %.4f | %.3f |\n",
                    cairn::WorldName(c.world), seed, s.vertex_count(), s.edges.size(), k, g, e,
                    g / e, a == b ? "yes" : "no", greedy.seconds, best.seconds);
        Row("exhaustive", {{"world", cairn::WorldName(c.world)},
                           {"seed", seed},
                           {"vertices", s.vertex_count()},
                           {"k", k},
                           {"greedy_gain", g},
                           {"exhaustive_gain", e},
                           {"same_set", a == b},
                           {"greedy_seconds", greedy.seconds},
                           {"exhaustive_seconds", best.seconds}});
      }
    }
  }
  return Status::Ok();
}

// ---------------------------------------------------------------------------------------------
// 4: ATE with anchors.

constexpr double kPriorSigmaT = 0.05;   // metres per axis
constexpr double kPriorSigmaR = 0.005;  // radians per axis

// Pose measured = truth perturbed by N(0, sigma) on the right (position-only: just the position).
std::array<double, 7> NoisyTruth(const cairn::SimulatedGraph& truth, size_t i, std::mt19937* rng) {
  std::normal_distribution<double> nt(0.0, kPriorSigmaT), nr(0.0, kPriorSigmaR);
  std::array<double, 7> x{};
  const auto& g = truth.ground_truth[i];
  if (truth.kind == cairn::VertexKind::kSE2) {
    x = {g[0] + nt(*rng), g[1] + nt(*rng), g[2] + nr(*rng), 0, 0, 0, 0};
  } else {
    Eigen::Quaterniond q(g[6], g[3], g[4], g[5]);
    const Eigen::Vector3d w(nr(*rng), nr(*rng), nr(*rng));
    q = q * Eigen::Quaterniond(Eigen::AngleAxisd(
                w.norm(), w.norm() > 0 ? w.normalized() : Eigen::Vector3d::UnitX()));
    q.normalize();
    x = {g[0] + nt(*rng), g[1] + nt(*rng), g[2] + nt(*rng), q.x(), q.y(), q.z(), q.w()};
  }
  return x;
}

// Optimizes `base` (already optimized without anchors) with priors on `anchors` (analysis
// indices = trajectory order here), vertex 0 FIX'd at its true pose, and returns the ATE rmse
// unaligned (the frame is the priors') .
Status AnchoredAte(const cairn::PoseGraph& base, const cairn::SimulatedGraph& truth,
                   const cairn::PoseGraph& truth_graph, const std::vector<int>& anchors,
                   cairn::AnchorPriorKind kind, uint32_t seed, double* rmse) {
  cairn::PoseGraph graph = base;
  std::mt19937 rng(seed);
  const bool se2 = truth.kind == cairn::VertexKind::kSE2;
  const double wt = 1.0 / (kPriorSigmaT * kPriorSigmaT);
  // SE2 error in radians; SE3 error q.vec() ~ theta / 2, so sigma_qvec = sigma / 2.
  const double wr = se2 ? 1.0 / (kPriorSigmaR * kPriorSigmaR) : 4.0 / (kPriorSigmaR * kPriorSigmaR);
  for (int a : anchors) {
    const std::array<double, 7> z = NoisyTruth(truth, a, &rng);
    cairn::Factor prior;
    CAIRN_RETURN_IF_ERROR(
        cairn::MakeAnchorPrior(graph, truth.ids[a], kind, z.data(), wt, wr, &prior));
    CAIRN_RETURN_IF_ERROR(graph.AddFactor(prior));
  }
  CAIRN_RETURN_IF_ERROR(graph.SetEstimate(truth.ids[0], truth.ground_truth[0].data()));
  CAIRN_RETURN_IF_ERROR(graph.SetFixed(truth.ids[0], true));
  cairn::OptimizerOptions options = cairn::OptimizerOptions::FromEstimates();
  options.max_iterations = 100;
  cairn::OptimizerSummary summary;
  CAIRN_RETURN_IF_ERROR(SolveAndNote(&graph, options, &summary));
  return cairn::internal::GraphAteRmse(graph, truth_graph, cairn::AlignmentType::kNone, rmse);
}

Status AteTable(const cairn::FactorRegistry& registry) {
  std::printf(
      "\n"
      "ATE rmse (m, unaligned: vertex 0 FIX'd at its true pose, anchors as priors of sigma %.3g m "
      "/ %.3g rad on truth + noise), mean over %d simulations (random: %d draws each)\n\n",
      kPriorSigmaT, kPriorSigmaR, FLAGS_ate_seeds, FLAGS_random_draws);
  cairn::cli::PrintMarkdownHeader({"world", "poses", "prior", "k", "no anchors", "greedy (D-opt)",
                                   "evenly spaced", "random", "greedy best?"});
  for (const Case& c :
       {Case{cairn::World::kCorridor, 1000, 0.0}, Case{cairn::World::kManhattan, 1000, 0.05},
        Case{cairn::World::kSphere, 900, 0.02}, Case{cairn::World::kGarage, 1000, 0.1}}) {
    for (cairn::AnchorPriorKind kind :
         {cairn::AnchorPriorKind::kPose, cairn::AnchorPriorKind::kPosition}) {
      for (int k : {3, 10}) {
        double none = 0.0, greedy = 0.0, even = 0.0, random = 0.0;
        int poses = 0;
        for (int seed = 1; seed <= FLAGS_ate_seeds; ++seed) {
          cairn::PoseGraph graph(&registry), truth_graph(&registry);
          cairn::SimulatedGraph truth;
          CAIRN_RETURN_IF_ERROR(
              Simulated(c.world, c.poses, c.loops, seed, registry, &graph, &truth));
          CAIRN_RETURN_IF_ERROR(cairn::GroundTruthGraph(truth, &registry, &truth_graph));
          cairn::OptimizerSummary summary;
          CAIRN_RETURN_IF_ERROR(
              SolveAndNote(&graph, cairn::OptimizerOptions::FromEstimates(), &summary));
          poses = static_cast<int>(truth.ids.size());
          cairn::GraphStructure s;
          CAIRN_RETURN_IF_ERROR(
              cairn::BuildGraphStructure(graph, cairn::WeightRule::kGeometricMean, &s));
          // The selection models the priors it will get: weights per tangent unit (SE3 delta:
          // the q.vec() information, 4 / sigma^2); position priors carry no rotation information.
          const bool se2 = truth.kind == cairn::VertexKind::kSE2;
          cairn::AnchorOptions options;
          options.count = k;
          options.translation_weight = 1.0 / (kPriorSigmaT * kPriorSigmaT);
          options.rotation_weight = kind == cairn::AnchorPriorKind::kPosition
                                        ? 1e-9
                                        : (se2 ? 1.0 : 4.0) / (kPriorSigmaR * kPriorSigmaR);
          cairn::AnchorSelection selection;
          CAIRN_RETURN_IF_ERROR(
              cairn::SelectAnchors(s, options, cairn::AnchorMethod::kGreedy, &selection));
          std::vector<int> chosen, spaced, drawn;
          // Analysis index == trajectory index (ids 0..n-1 in order).
          for (const auto& p : selection.picks) chosen.push_back(p.index);
          for (int i = 1; i <= k; ++i)
            spaced.push_back(static_cast<int>(std::lround(i * (poses - 1.0) / k)));
          double r = 0.0;
          CAIRN_RETURN_IF_ERROR(AnchoredAte(graph, truth, truth_graph, {}, kind, seed, &r));
          none += r;
          CAIRN_RETURN_IF_ERROR(AnchoredAte(graph, truth, truth_graph, chosen, kind, seed, &r));
          greedy += r;
          CAIRN_RETURN_IF_ERROR(AnchoredAte(graph, truth, truth_graph, spaced, kind, seed, &r));
          even += r;
          std::mt19937 rng(1000 + seed);
          for (int d = 0; d < FLAGS_random_draws; ++d) {
            std::vector<int> all(poses - 1);
            std::iota(all.begin(), all.end(), 1);
            std::shuffle(all.begin(), all.end(), rng);
            drawn.assign(all.begin(), all.begin() + k);
            CAIRN_RETURN_IF_ERROR(AnchoredAte(graph, truth, truth_graph, drawn, kind, seed, &r));
            random += r / FLAGS_random_draws;
          }
        }
        const double n = FLAGS_ate_seeds;
        const char* prior = kind == cairn::AnchorPriorKind::kPose ? "pose" : "position";
        std::printf("| %s | %d | %s | %d | %.3f | %.3f | %.3f | %.3f | %s |\n",
                    cairn::WorldName(c.world), poses, prior, k, none / n, greedy / n, even / n,
                    random / n, greedy <= even && greedy <= random ? "yes" : "no");
        Row("ate", {{"world", cairn::WorldName(c.world)},
                    {"poses", poses},
                    {"prior", prior},
                    {"k", k},
                    {"ate_none", none / n},
                    {"ate_greedy", greedy / n},
                    {"ate_even", even / n},
                    {"ate_random", random / n}});
      }
    }
  }
  return Status::Ok();
}

// ---------------------------------------------------------------------------------------------
// 5: rank correlation.

std::vector<double> Ranks(const std::vector<double>& v) {
  std::vector<int> order(v.size());
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(), [&](int a, int b) { return v[a] < v[b]; });
  std::vector<double> rank(v.size());
  for (size_t i = 0; i < order.size();) {
    size_t j = i;
    while (j + 1 < order.size() && v[order[j + 1]] == v[order[i]]) ++j;
    for (size_t t = i; t <= j; ++t) rank[order[t]] = 0.5 * (i + j);  // average rank of ties
    i = j + 1;
  }
  return rank;
}

double Spearman(const std::vector<double>& a, const std::vector<double>& b) {
  const std::vector<double> ra = Ranks(a), rb = Ranks(b);
  const double n = static_cast<double>(a.size());
  const double ma = std::accumulate(ra.begin(), ra.end(), 0.0) / n,
               mb = std::accumulate(rb.begin(), rb.end(), 0.0) / n;
  double sab = 0, saa = 0, sbb = 0;
  for (size_t i = 0; i < a.size(); ++i) {
    sab += (ra[i] - ma) * (rb[i] - mb);
    saa += (ra[i] - ma) * (ra[i] - ma);
    sbb += (rb[i] - mb) * (rb[i] - mb);
  }
  return saa > 0 && sbb > 0 ? sab / std::sqrt(saa * sbb) : 0.0;
}

Status RankTable(const cairn::FactorRegistry& registry) {
  std::printf(
      "\n"
      "Information gain vs the exact change of log det FIM for single candidate loop closures "
      "(base: odometry + the other loops, optimized)\n\n");
  cairn::cli::PrintMarkdownHeader({"world", "poses", "base loops", "candidates",
                                   "Spearman (D-opt gain)", "Spearman (T-opt gain)",
                                   "top-5 overlap", "gain s (all)", "exact s (all)"});
  struct Case {
    cairn::World world;
    int poses;
  };
  for (const Case& c : {Case{cairn::World::kManhattan, 400}, Case{cairn::World::kSphere, 400},
                        Case{cairn::World::kGarage, 400}, Case{cairn::World::kGrid3d, 400}}) {
    for (uint32_t seed = 1; seed <= 2; ++seed) {
      cairn::PoseGraph full(&registry);
      cairn::SimulatedGraph truth;
      CAIRN_RETURN_IF_ERROR(Simulated(c.world, c.poses, 1.0, seed, registry, &full, &truth));
      const size_t loops = truth.loop_closures;
      if (loops < 4) continue;
      // Candidates: a random subset of the loops (at most --candidates, at most half).
      std::vector<size_t> loop_index(loops);
      std::iota(loop_index.begin(), loop_index.end(), truth.odometry_factors);
      std::mt19937 rng(seed);
      std::shuffle(loop_index.begin(), loop_index.end(), rng);
      const size_t count = std::min<size_t>(FLAGS_candidates, loops / 2);
      std::vector<bool> is_candidate(full.factors().size(), false);
      for (size_t i = 0; i < count; ++i) is_candidate[loop_index[i]] = true;
      cairn::PoseGraph base(&registry);
      for (const cairn::Vertex& v : full.vertices()) CAIRN_RETURN_IF_ERROR(base.AddVertex(v));
      std::vector<cairn::CandidateSet> sets;
      for (size_t f = 0; f < full.factors().size(); ++f) {
        if (is_candidate[f]) {
          sets.push_back({"factor " + std::to_string(f), {full.factors()[f]}});
        } else {
          CAIRN_RETURN_IF_ERROR(base.AddFactor(full.factors()[f]));
        }
      }
      cairn::OptimizerSummary summary;
      CAIRN_RETURN_IF_ERROR(
          SolveAndNote(&base, cairn::OptimizerOptions::FromEstimates(), &summary));
      cairn::cli::WallTimer timer;
      cairn::GraphStructure s;
      CAIRN_RETURN_IF_ERROR(
          cairn::BuildGraphStructure(base, cairn::WeightRule::kGeometricMean, &s));
      cairn::InformationGainEvaluator evaluator;
      CAIRN_RETURN_IF_ERROR(evaluator.Init(s));
      std::vector<double> predicted, t_gain, exact;
      for (const cairn::CandidateSet& set : sets) {
        std::vector<cairn::WeightedEdge> edges;
        CAIRN_RETURN_IF_ERROR(
            cairn::CandidateEdges(base, s, set, cairn::WeightRule::kGeometricMean, &edges));
        cairn::InformationGain gain;
        CAIRN_RETURN_IF_ERROR(evaluator.Evaluate(edges, &gain));
        predicted.push_back(gain.d_opt_gain);
        t_gain.push_back(gain.t_opt_gain);
      }
      const double gain_seconds = timer.Seconds();
      timer.Restart();
      double base_exact = 0.0;
      CAIRN_RETURN_IF_ERROR(cairn::ComputeExactFisherLogDeterminant(base, &base_exact, nullptr));
      for (const cairn::CandidateSet& set : sets) {
        cairn::PoseGraph grown = base;
        for (const cairn::Factor& f : set.factors) CAIRN_RETURN_IF_ERROR(grown.AddFactor(f));
        double value = 0.0;
        CAIRN_RETURN_IF_ERROR(cairn::ComputeExactFisherLogDeterminant(grown, &value, nullptr));
        exact.push_back(value - base_exact);
      }
      const double exact_seconds = timer.Seconds();
      // Top-5 overlap.
      auto top = [](const std::vector<double>& v) {
        std::vector<int> order(v.size());
        std::iota(order.begin(), order.end(), 0);
        std::sort(order.begin(), order.end(), [&](int a, int b) { return v[a] > v[b]; });
        order.resize(std::min<size_t>(5, order.size()));
        std::sort(order.begin(), order.end());
        return order;
      };
      const std::vector<int> tp = top(predicted), te = top(exact);
      std::vector<int> common;
      std::set_intersection(tp.begin(), tp.end(), te.begin(), te.end(), std::back_inserter(common));
      const double rho = Spearman(predicted, exact), rho_t = Spearman(t_gain, exact);
      std::printf("| %s (seed %u) | %zu | %zu | %zu | %.3f | %.3f | %zu/5 | %.4f | %.3f |\n",
                  cairn::WorldName(c.world), seed, truth.ids.size(), loops - count, count, rho,
                  rho_t, common.size(), gain_seconds, exact_seconds);
      Row("rank_correlation", {{"world", cairn::WorldName(c.world)},
                               {"seed", seed},
                               {"poses", truth.ids.size()},
                               {"candidates", count},
                               {"spearman_d_opt", rho},
                               {"spearman_t_opt", rho_t},
                               {"top5_overlap", common.size()},
                               {"gain_seconds", gain_seconds},
                               {"exact_seconds", exact_seconds}});
    }
  }
  return Status::Ok();
}

}  // namespace

int main(int argc, char** argv) {
  cairn::cli::Start("graph-structure analysis benchmark: cairn_bench_analysis --data_dir=DIR",
                    &argc, &argv);
  cairn::FactorRegistry registry;
  cairn::cli::ExitIfError(cairn::RegisterBuiltinFactors(&registry));
  if (!FLAGS_skip_datasets) {
    std::vector<cairn::cli::DatasetFile> files;
    cairn::cli::ExitIfError(cairn::cli::FindDatasets(FLAGS_data_dir, FLAGS_datasets, &files));
    const std::vector<std::string> anchor_names = cairn::cli::SplitList(FLAGS_anchor_datasets);
    cairn::cli::PrintMarkdownHeader({"dataset",
                                     "kind",
                                     "V",
                                     "E",
                                     "T-opt",
                                     "log trees",
                                     "tau_t",
                                     "tau_r",
                                     "D-opt lower",
                                     "D-opt approx",
                                     "D-opt upper",
                                     "exact log det FIM",
                                     "rel. gap (approx)",
                                     "in bounds",
                                     "final chi2",
                                     "T-opt s",
                                     "tree-conn. s",
                                     "D-opt+bounds s",
                                     "exact s",
                                     "optimize s",
                                     "peak MB"});
    std::vector<std::pair<std::string, cairn::PoseGraph>> for_anchors;
    for (const auto& file : files) {
      if (file.path.empty()) {
        std::printf("| %s | missing |\n", file.name.c_str());
        continue;
      }
      cairn::PoseGraph graph(&registry);
      const Status status = DatasetRow(file, &graph);
      if (!status.ok()) {
        std::printf("| %s | failed: %s |\n", file.name.c_str(), status.message().c_str());
        continue;
      }
      std::fflush(stdout);
      if (std::find(anchor_names.begin(), anchor_names.end(), file.name) != anchor_names.end()) {
        for_anchors.emplace_back(file.name, std::move(graph));
      }
    }
    for (const auto& [name, graph] : for_anchors) {
      cairn::cli::ExitIfError(AnchorTable(name, graph));
      std::fflush(stdout);
    }
  }
  cairn::cli::ExitIfError(ExhaustiveTable(registry));
  cairn::cli::ExitIfError(AteTable(registry));
  cairn::cli::ExitIfError(RankTable(registry));
  std::printf("\npeak RSS %.1f MB\n", cairn::cli::PeakRssMegabytes());
  cairn::cli::ExitIfError(cairn::cli::WriteJson(FLAGS_json, json_rows));
  return 0;
}
