// cairn_analyze: graph-structure analysis of a pose graph (Khosoussi et al.; Y. Chen's thesis):
// T-optimality, tree-connectivity (log weighted number of spanning trees of the reduced
// translation / rotation Laplacians), the D-optimality approximation of the Fisher information
// with its bounds and the exact log-det of the FIM at the file's estimate; optionally the k
// poses best to anchor (greedy, objective after each pick) and a ranking of candidate edge sets
// by information gain.
//
//   cairn_analyze --input=intel.g2o [--optimize] [--anchors=K] [--candidates=FILE] [--json=PATH]
//
// Candidate file: g2o edge lines of the graph's relative-pose tag between existing vertices;
// "CANDIDATE name" starts a named set holding the lines up to the next CANDIDATE line; without
// CANDIDATE lines each edge is its own set ("line N"). '#' lines are comments.
//
// JSON (--json): vertices, edges, t_optimality, tree_connectivity (log number of spanning trees
// of the unweighted graph), tree_connectivity_translation / _rotation (log weighted number: the
// reduced weighted Laplacians' log-dets), d_opt_approx, d_opt_lower, d_opt_upper, d_opt_exact
// (null when the FIM is singular, with d_opt_exact_error saying why), fim_dimension, seconds_* per
// metric, anchors (a list of {id, objective} in pick order) and candidates (ranked: name, edges,
// d_opt_gain, tree_connectivity_{translation,rotation}_gain, t_opt_gain).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <string>
#include <vector>

#include <gflags/gflags.h>

#include "cairn/analysis/anchor_selection.h"
#include "cairn/analysis/edge_weights.h"
#include "cairn/analysis/fisher_information.h"
#include "cairn/analysis/information_gain.h"
#include "cairn/analysis/tree_connectivity.h"
#include "cairn/analysis/weighted_laplacian.h"
#include "cairn/cli/factors.h"
#include "cairn/cli/failure.h"
#include "cairn/cli/json_output.h"
#include "cairn/cli/list_flags.h"
#include "cairn/cli/markdown_table.h"
#include "cairn/cli/output_paths.h"
#include "cairn/cli/startup.h"
#include "cairn/cli/timers.h"
#include "cairn/core/graph_io.h"
#include "cairn/core/information.h"
#include "cairn/solvers/chordal_initialization.h"
#include "cairn/solvers/optimizer.h"

DEFINE_string(
    plugins, "",
    "factor plugins to load before reading the input (comma-separated shared libraries, as "
    "cairn_optimize --plugins), so files with their tags can be read");
DEFINE_string(input, "", "pose graph (.g2o or TORO .graph)");
DEFINE_string(format, "auto", "auto (from the extension), g2o, toro");
DEFINE_bool(optimize, false, "optimize the graph first (the metrics are taken at the estimate)");
DEFINE_bool(chordal, false, "with --optimize: start from the chordal initialization");
DEFINE_int32(anchors, 0,
             "choose this many anchor poses (greedy, gains kept exact by rank-1 updates)");
DEFINE_double(
    anchor_translation_weight, 0.0,
    "anchor prior translation information per m^2; 0: the median edge translation weight");
DEFINE_double(
    anchor_rotation_weight, 0.0,
    "anchor prior rotation information (tangent units); 0: the median edge rotation weight");
DEFINE_string(candidates, "", "candidate edge sets to rank by information gain (g2o edge lines)");
DEFINE_double(max_factor_nonzeros, cairn::InformationGainOptions().max_factor_nonzeros,
              "a candidate set of more than 64 edges is measured by refactorizing the graph with "
              "it; refuse a set whose factor would hold more nonzeros (12 bytes each)");
DEFINE_string(weight_rule, "geometric_mean", "isotropic weights: geometric_mean or trace_mean");
DEFINE_string(json, "", "write the results as JSON to this path");

namespace {

using cairn::cli::Fail;
using cairn::cli::Json;

// The median of the edges' `weight` (translation or rotation): the default anchor prior weight.
double MedianEdgeWeight(const cairn::GraphStructure& s, double cairn::WeightedEdge::*weight) {
  std::vector<double> values;
  for (const cairn::WeightedEdge& edge : s.edges) values.push_back(edge.*weight);
  std::nth_element(values.begin(), values.begin() + values.size() / 2, values.end());
  return values[values.size() / 2];
}

// The flags that no parser checks, and --weight_rule.
cairn::Status CheckFlags(cairn::WeightRule* rule) {
  if (FLAGS_anchors < 0) return cairn::Status::InvalidArgument("--anchors must be >= 0");
  if (FLAGS_chordal && !FLAGS_optimize) {
    return cairn::Status::InvalidArgument(
        "--chordal needs --optimize (it is the optimizer's start)");
  }
  constexpr double kMaxWeight = cairn::kMaxInformationEntry;  // 1e100, as information entries
  if (!(FLAGS_anchor_translation_weight >= 0.0 && FLAGS_anchor_translation_weight <= kMaxWeight) ||
      !(FLAGS_anchor_rotation_weight >= 0.0 && FLAGS_anchor_rotation_weight <= kMaxWeight)) {
    return cairn::Status::InvalidArgument("--anchor_*_weight must be in [0, 1e100]");
  }
  if (!(FLAGS_max_factor_nonzeros > 0.0 && std::isfinite(FLAGS_max_factor_nonzeros)))
    return cairn::Status::InvalidArgument("--max_factor_nonzeros must be finite and > 0");
  if (FLAGS_weight_rule == "geometric_mean") {
    *rule = cairn::WeightRule::kGeometricMean;
  } else if (FLAGS_weight_rule == "trace_mean") {
    *rule = cairn::WeightRule::kTraceMean;
  } else {
    return cairn::Status::InvalidArgument("--weight_rule: unknown rule '" + FLAGS_weight_rule +
                                          "' (geometric_mean, trace_mean)");
  }
  return cairn::Status::Ok();
}

int Main(int argc, char** argv) {
  cairn::cli::Start(
      "graph-structure analysis: cairn_analyze --input=FILE [--anchors=K] [--candidates=FILE] "
      "[--json=PATH]",
      &argc, &argv, cairn::cli::OpenMp::kAsIs, {"input"});
  cairn::WeightRule rule = cairn::WeightRule::kGeometricMean;
  cairn::cli::ExitIfError(CheckFlags(&rule));
  cairn::cli::ExitIfError(cairn::cli::CheckOutputs({{"json", FLAGS_json}}));
  cairn::cli::ExitIfError(cairn::cli::CheckOutputsAreNotInputs(
      {{"json", FLAGS_json}}, {{"input", FLAGS_input}, {"candidates", FLAGS_candidates}}));
  cairn::FactorRegistry registry;
  cairn::Status status = cairn::cli::RegisterFactors(FLAGS_plugins, &registry);
  if (!status.ok()) return Fail(status);
  cairn::GraphFormat format;
  status = cairn::ParseGraphFormat(FLAGS_format, &format);
  if (!status.ok()) return Fail(status.WithPrefix("--format"));
  cairn::PoseGraph graph(&registry);
  status = cairn::ReadGraph(FLAGS_input, format, cairn::ReadOptions(), &graph, nullptr);
  if (!status.ok()) return Fail(status);
  bool converged = true;  // no solve without --optimize
  if (FLAGS_optimize) {
    if (FLAGS_chordal) status = cairn::InitializeChordal(&graph);
    cairn::OptimizerSummary summary;
    // From the file's estimates (or --chordal's guess), as the flags say.
    if (status.ok())
      status = cairn::Optimize(&graph, cairn::OptimizerOptions::FromEstimates(), &summary);
    if (!status.ok()) return Fail(status);
    std::printf("optimized: chi2 %.6g -> %.6g in %d iterations (%s)\n", summary.initial_chi2,
                summary.final_chi2, summary.iterations, summary.termination.c_str());
    converged = summary.converged;
  }

  cairn::cli::WallTimer timer;
  cairn::GraphStructure structure;
  status = cairn::BuildGraphStructure(graph, rule, &structure);
  if (!status.ok()) return Fail(status);
  double t_optimality = 0.0;
  status = cairn::ComputeTOptimality(structure, &t_optimality);
  const double t_opt_seconds = timer.Seconds();
  cairn::TreeConnectivity tc;
  timer.Restart();
  if (status.ok()) status = cairn::ComputeTreeConnectivity(structure, &tc);
  const double tc_seconds = timer.Seconds();
  cairn::DOptimality d;
  timer.Restart();
  if (status.ok()) status = cairn::ComputeDOptimality(graph, rule, &d);
  const double d_seconds = timer.Seconds();
  if (!status.ok()) return Fail(status);
  double exact = 0.0;
  int dimension = 0;
  timer.Restart();
  const cairn::Status exact_status =
      cairn::ComputeExactFisherLogDeterminant(graph, &exact, &dimension);
  const double exact_seconds = timer.Seconds();

  std::printf("%s: %d vertices, %zu edges (%s), %d factors not modelled\n", FLAGS_input.c_str(),
              structure.vertex_count(), structure.edges.size(),
              cairn::VertexKindName(structure.kind), structure.ignored_factors);
  std::printf("T-optimality                     %.6g\n", t_optimality);
  std::printf("tree-connectivity (unweighted)   %.6g  (log number of spanning trees)\n",
              tc.unweighted);
  std::printf("tree-connectivity translation    %.6g\n", tc.translation);
  std::printf("tree-connectivity rotation       %.6g\n", tc.rotation);
  std::printf("D-opt approximation              %.6g  (%d tau_t + %d tau_r)\n", d.approximation,
              structure.translation_dim, structure.rotation_dim);
  std::printf("D-opt lower / upper bound        %.6g / %.6g\n", d.lower, d.upper);
  if (exact_status.ok()) {
    std::printf(
        "exact log det FIM                %.6g  (dimension %d; relative gap of the approximation "
        "%.3g)\n",
        exact, dimension, (d.approximation - exact) / std::abs(exact));
  } else {
    std::printf("exact log det FIM                unavailable: %s\n",
                exact_status.message().c_str());
  }
  std::printf("seconds: T-opt %.4f, tree-connectivity %.4f, D-opt with bounds %.4f, exact %.4f\n",
              t_opt_seconds, tc_seconds, d_seconds, exact_seconds);

  // The graph, each metric, then the seconds each took.
  Json json = {{"input", FLAGS_input},
               {"kind", cairn::VertexKindName(structure.kind)},
               {"vertices", structure.vertex_count()},
               {"edges", structure.edges.size()},
               {"weight_rule", cairn::WeightRuleName(rule)},
               {"converged", converged}};
  json["t_optimality"] = t_optimality;
  json.update({{"tree_connectivity", tc.unweighted},
               {"tree_connectivity_translation", tc.translation},
               {"tree_connectivity_rotation", tc.rotation}});
  json.update(
      {{"d_opt_approx", d.approximation}, {"d_opt_lower", d.lower}, {"d_opt_upper", d.upper}});
  json["fim_dimension"] = dimension;
  // Always present: null (with the reason) when the FIM is singular.
  json["d_opt_exact"] = exact_status.ok() ? Json(exact) : Json();
  if (!exact_status.ok()) json["d_opt_exact_error"] = exact_status.message();
  json.update({{"seconds_t_optimality", t_opt_seconds},
               {"seconds_tree_connectivity", tc_seconds},
               {"seconds_d_opt", d_seconds},
               {"seconds_exact", exact_seconds}});

  Json anchors = Json::array();
  if (FLAGS_anchors > 0) {
    cairn::AnchorOptions options;
    options.count = FLAGS_anchors;
    options.translation_weight =
        FLAGS_anchor_translation_weight > 0.0
            ? FLAGS_anchor_translation_weight
            : MedianEdgeWeight(structure, &cairn::WeightedEdge::translation);
    options.rotation_weight = FLAGS_anchor_rotation_weight > 0.0
                                  ? FLAGS_anchor_rotation_weight
                                  : MedianEdgeWeight(structure, &cairn::WeightedEdge::rotation);
    cairn::AnchorSelection selection;
    status = cairn::SelectAnchors(structure, options, cairn::AnchorMethod::kGreedy, &selection);
    if (!status.ok()) return Fail(status.WithPrefix("--anchors"));
    std::printf(
        "\n"
        "anchors (weights %.4g / %.4g; objective = D-opt approximation with the anchors, %.6g "
        "without; %.3f s, %lld gain evaluations):\n",
        options.translation_weight, options.rotation_weight, selection.initial_objective,
        selection.seconds, selection.gain_evaluations);
    cairn::cli::PrintMarkdownHeader({"pick", "vertex id", "objective"});
    for (size_t k = 0; k < selection.picks.size(); ++k) {
      const cairn::AnchorPick& pick = selection.picks[k];
      std::printf("| %zu | %lld | %.6g |\n", k + 1, static_cast<long long>(pick.id),
                  pick.objective);
      anchors.push_back({{"id", pick.id}, {"objective", pick.objective}});
    }
    json.update({{"anchor_translation_weight", options.translation_weight},
                 {"anchor_rotation_weight", options.rotation_weight},
                 {"anchor_initial_objective", selection.initial_objective},
                 {"anchor_seconds", selection.seconds}});
  }

  Json candidates = Json::array();
  if (!FLAGS_candidates.empty()) {
    std::vector<cairn::CandidateSet> sets;
    status = cairn::ReadCandidateSets(FLAGS_candidates, graph, &sets);
    if (!status.ok()) return Fail(status);
    std::vector<cairn::InformationGain> ranked;
    timer.Restart();
    cairn::InformationGainOptions options;
    options.max_factor_nonzeros = FLAGS_max_factor_nonzeros;
    status = cairn::RankCandidateSets(graph, sets, rule, &ranked, options);
    if (!status.ok()) return Fail(status.WithPrefix("--candidates"));
    std::printf("\ncandidates ranked by D-opt gain (%.4f s):\n", timer.Seconds());
    cairn::cli::PrintMarkdownHeader(
        {"rank", "candidate", "edges", "D-opt gain", "tau_t gain", "tau_r gain", "T-opt gain"});
    for (size_t k = 0; k < ranked.size(); ++k) {
      const cairn::InformationGain& g = ranked[k];
      std::printf("| %zu | %s | %d | %.6g | %.6g | %.6g | %.6g |\n", k + 1, g.name.c_str(), g.edges,
                  g.d_opt_gain, g.translation_tau_gain, g.rotation_tau_gain, g.t_opt_gain);
      candidates.push_back({{"name", g.name},
                            {"edges", g.edges},
                            {"d_opt_gain", g.d_opt_gain},
                            {"tree_connectivity_translation_gain", g.translation_tau_gain},
                            {"tree_connectivity_rotation_gain", g.rotation_tau_gain},
                            {"t_opt_gain", g.t_opt_gain}});
    }
  }

  json["anchors"] = anchors;
  json["candidates"] = candidates;
  status = cairn::cli::WriteJson(FLAGS_json, json);
  if (!status.ok()) return Fail(status);
  return 0;
}

}  // namespace

int main(int argc, char** argv) { return cairn::cli::RunGuarded(Main, argc, argv); }
