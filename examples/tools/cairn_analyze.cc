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
// (null when the FIM is singular, with d_opt_exact_error saying why), fim_dimension, seconds_* per metric, anchors (a list of
// {id, objective} in pick order) and candidates (ranked: name, edges, d_opt_gain,
// tree_connectivity_{translation,rotation}_gain, t_opt_gain).
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <limits>
#include <string>
#include <vector>

#include <gflags/gflags.h>
#include <glog/logging.h>

#include "cairn/analysis/anchor_selection.h"
#include "cairn/core/atomic_file.h"
#include "cairn/solvers/chordal_initialization.h"
#include "cairn/analysis/edge_weights.h"
#include "cairn/core/factor_plugin.h"
#include "cairn/analysis/fisher_information.h"
#include "cairn/core/graph_io.h"
#include "cairn/analysis/information_gain.h"
#include "cairn/toolkit/json_writer.h"
#include "cairn/solvers/optimizer.h"
#include "cairn/analysis/tree_connectivity.h"
#include "cairn/analysis/weighted_laplacian.h"
#include "cairn/factors/builtin_factors.h"

DEFINE_string(plugins, "",
              "factor plugins to load before reading the input (comma-separated shared libraries, as "
              "cairn_optimize --plugins), so files with their tags can be read");
DEFINE_string(input, "", "pose graph (.g2o or TORO .graph)");
DEFINE_string(format, "auto", "auto (from the extension), g2o, toro");
DEFINE_bool(optimize, false, "optimize the graph first (the metrics are taken at the estimate)");
DEFINE_bool(chordal, false, "with --optimize: start from the chordal initialization");
DEFINE_int32(anchors, 0, "choose this many anchor poses (greedy, lazy queue, factor reuse)");
DEFINE_double(anchor_translation_weight, 0.0,
              "anchor prior translation information per m^2; 0: the median edge translation weight");
DEFINE_double(anchor_rotation_weight, 0.0,
              "anchor prior rotation information (tangent units); 0: the median edge rotation weight");
DEFINE_string(candidates, "", "candidate edge sets to rank by information gain (g2o edge lines)");
DEFINE_string(weight_rule, "geometric_mean", "isotropic weights: geometric_mean or trace_mean");
DEFINE_string(json, "", "write the results as JSON to this path");

namespace {

int Fail(const cairn::Status& status) {
  std::cerr << "cairn_analyze: " << status.message() << "\n";
  return 1;
}

double Since(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

double Median(std::vector<double> values) {
  std::nth_element(values.begin(), values.begin() + values.size() / 2, values.end());
  return values[values.size() / 2];
}

}  // namespace

int main(int argc, char** argv) {
  gflags::SetUsageMessage("graph-structure analysis: cairn_analyze --input=FILE [--anchors=K] "
                          "[--candidates=FILE] [--json=PATH]");
  gflags::ParseCommandLineFlags(&argc, &argv, true);
  google::InitGoogleLogging(argv[0]);
  FLAGS_logtostderr = true;
  if (FLAGS_input.empty()) return Fail(cairn::Status::InvalidArgument("--input is required"));
  if (FLAGS_anchors < 0) return Fail(cairn::Status::InvalidArgument("--anchors must be >= 0"));
  if (FLAGS_chordal && !FLAGS_optimize) {
    return Fail(cairn::Status::InvalidArgument("--chordal needs --optimize (it is the optimizer's start)"));
  }
  if (!(FLAGS_anchor_translation_weight >= 0.0) || !(FLAGS_anchor_rotation_weight >= 0.0)) {
    return Fail(cairn::Status::InvalidArgument("--anchor_*_weight must be >= 0"));
  }
  cairn::WeightRule rule;
  if (FLAGS_weight_rule == "geometric_mean") {
    rule = cairn::WeightRule::kGeometricMean;
  } else if (FLAGS_weight_rule == "trace_mean") {
    rule = cairn::WeightRule::kTraceMean;
  } else {
    return Fail(cairn::Status::InvalidArgument("--weight_rule: unknown rule '" + FLAGS_weight_rule +
                                               "' (geometric_mean, trace_mean)"));
  }
  cairn::FactorRegistry registry;
  cairn::Status status = cairn::RegisterBuiltinFactors(&registry);
  if (status.ok()) status = cairn::LoadFactorPlugins(FLAGS_plugins, &registry);
  if (!status.ok()) return Fail(status);
  cairn::GraphFormat format;
  status = cairn::ParseGraphFormat(FLAGS_format, &format);
  if (!status.ok()) return Fail(status.WithPrefix("--format"));
  cairn::PoseGraph graph(&registry);
  status = cairn::ReadGraph(FLAGS_input, format, cairn::ReadOptions(), &graph, nullptr);
  if (!status.ok()) return Fail(status);
  if (FLAGS_optimize) {
    if (FLAGS_chordal) status = cairn::InitializeChordal(&graph);
    cairn::OptimizerSummary summary;
    if (status.ok()) status = cairn::Optimize(&graph, cairn::OptimizerOptions(), &summary);
    if (!status.ok()) return Fail(status);
    std::printf("optimized: chi2 %.6g -> %.6g in %d iterations (%s)\n", summary.initial_chi2, summary.final_chi2,
                summary.iterations, summary.termination.c_str());
  }

  auto start = std::chrono::steady_clock::now();
  cairn::GraphStructure structure;
  status = cairn::BuildGraphStructure(graph, rule, &structure);
  if (!status.ok()) return Fail(status);
  double t_optimality = 0.0;
  status = cairn::ComputeTOptimality(structure, &t_optimality);
  const double t_opt_seconds = Since(start);
  cairn::TreeConnectivity tc;
  start = std::chrono::steady_clock::now();
  if (status.ok()) status = cairn::ComputeTreeConnectivity(structure, &tc);
  const double tc_seconds = Since(start);
  cairn::DOptimality d;
  start = std::chrono::steady_clock::now();
  if (status.ok()) status = cairn::ComputeDOptimality(graph, rule, &d);
  const double d_seconds = Since(start);
  if (!status.ok()) return Fail(status);
  double exact = 0.0;
  int dimension = 0;
  start = std::chrono::steady_clock::now();
  const cairn::Status exact_status = cairn::ComputeExactFisherLogDeterminant(graph, &exact, &dimension);
  const double exact_seconds = Since(start);

  std::printf("%s: %d vertices, %zu edges (%s), %d factors not modelled\n", FLAGS_input.c_str(),
              structure.vertex_count(), structure.edges.size(), cairn::VertexKindName(structure.kind),
              structure.ignored_factors);
  std::printf("T-optimality                     %.6g\n", t_optimality);
  std::printf("tree-connectivity (unweighted)   %.6g  (log number of spanning trees)\n", tc.unweighted);
  std::printf("tree-connectivity translation    %.6g\n", tc.translation);
  std::printf("tree-connectivity rotation       %.6g\n", tc.rotation);
  std::printf("D-opt approximation              %.6g  (%d tau_t + %d tau_r)\n", d.approximation,
              structure.translation_dim, structure.rotation_dim);
  std::printf("D-opt lower / upper bound        %.6g / %.6g\n", d.lower, d.upper);
  if (exact_status.ok()) {
    std::printf("exact log det FIM                %.6g  (dimension %d; relative gap of the approximation %.3g)\n",
                exact, dimension, (d.approximation - exact) / std::abs(exact));
  } else {
    std::printf("exact log det FIM                unavailable: %s\n", exact_status.message().c_str());
  }
  std::printf("seconds: T-opt %.4f, tree-connectivity %.4f, D-opt with bounds %.4f, exact %.4f\n", t_opt_seconds,
              tc_seconds, d_seconds, exact_seconds);

  cairn::JsonObject json;
  json.Add("input", FLAGS_input)
      .Add("kind", cairn::VertexKindName(structure.kind))
      .Add("vertices", structure.vertex_count())
      .Add("edges", static_cast<int>(structure.edges.size()))
      .Add("weight_rule", cairn::WeightRuleName(rule))
      .Add("t_optimality", t_optimality)
      .Add("tree_connectivity", tc.unweighted)
      .Add("tree_connectivity_translation", tc.translation)
      .Add("tree_connectivity_rotation", tc.rotation)
      .Add("d_opt_approx", d.approximation)
      .Add("d_opt_lower", d.lower)
      .Add("d_opt_upper", d.upper)
      .Add("fim_dimension", dimension);
  // Always present: null (with the reason) when the FIM is singular.
  json.Add("d_opt_exact", exact_status.ok() ? exact : std::numeric_limits<double>::quiet_NaN());
  if (!exact_status.ok()) json.Add("d_opt_exact_error", exact_status.message());
  json.Add("seconds_t_optimality", t_opt_seconds)
      .Add("seconds_tree_connectivity", tc_seconds)
      .Add("seconds_d_opt", d_seconds)
      .Add("seconds_exact", exact_seconds);

  std::string anchors_json = "[]";
  if (FLAGS_anchors > 0) {
    std::vector<double> wt, wr;
    for (const cairn::WeightedEdge& e : structure.edges) {
      wt.push_back(e.translation);
      wr.push_back(e.rotation);
    }
    cairn::AnchorOptions options;
    options.count = FLAGS_anchors;
    options.translation_weight = FLAGS_anchor_translation_weight > 0.0 ? FLAGS_anchor_translation_weight : Median(wt);
    options.rotation_weight = FLAGS_anchor_rotation_weight > 0.0 ? FLAGS_anchor_rotation_weight : Median(wr);
    cairn::AnchorSelection selection;
    status = cairn::SelectAnchors(structure, options, cairn::AnchorMethod::kLazyGreedy, &selection);
    if (!status.ok()) return Fail(status.WithPrefix("--anchors"));
    std::printf("\nanchors (weights %.4g / %.4g; objective = D-opt approximation with the anchors, %.6g without; "
                "%.3f s, %lld gain evaluations):\n",
                options.translation_weight, options.rotation_weight, selection.initial_objective, selection.seconds,
                selection.gain_evaluations);
    std::printf("| pick | vertex id | objective |\n|---|---|---|\n");
    anchors_json = "[";
    for (size_t k = 0; k < selection.picks.size(); ++k) {
      std::printf("| %zu | %lld | %.6g |\n", k + 1, static_cast<long long>(selection.picks[k].id),
                  selection.picks[k].objective);
      cairn::JsonObject pick;
      pick.Add("id", static_cast<double>(selection.picks[k].id)).Add("objective", selection.picks[k].objective);
      anchors_json += (k == 0 ? "" : ", ") + pick.ToString();
    }
    anchors_json += "]";
    json.Add("anchor_translation_weight", options.translation_weight)
        .Add("anchor_rotation_weight", options.rotation_weight)
        .Add("anchor_initial_objective", selection.initial_objective)
        .Add("anchor_seconds", selection.seconds);
  }

  std::string candidates_json = "[]";
  if (!FLAGS_candidates.empty()) {
    std::vector<cairn::CandidateSet> sets;
    status = cairn::ReadCandidateSets(FLAGS_candidates, graph, &sets);
    std::vector<cairn::InformationGain> ranked;
    start = std::chrono::steady_clock::now();
    if (status.ok()) status = cairn::RankCandidateSets(graph, sets, rule, &ranked);
    if (!status.ok()) return Fail(status);
    std::printf("\ncandidates ranked by D-opt gain (%.4f s):\n", Since(start));
    std::printf("| rank | candidate | edges | D-opt gain | tau_t gain | tau_r gain | T-opt gain |\n"
                "|---|---|---|---|---|---|---|\n");
    candidates_json = "[";
    for (size_t k = 0; k < ranked.size(); ++k) {
      const cairn::InformationGain& g = ranked[k];
      std::printf("| %zu | %s | %d | %.6g | %.6g | %.6g | %.6g |\n", k + 1, g.name.c_str(), g.edges, g.d_opt_gain,
                  g.translation_tau_gain, g.rotation_tau_gain, g.t_opt_gain);
      cairn::JsonObject row;
      row.Add("name", g.name)
          .Add("edges", g.edges)
          .Add("d_opt_gain", g.d_opt_gain)
          .Add("tree_connectivity_translation_gain", g.translation_tau_gain)
          .Add("tree_connectivity_rotation_gain", g.rotation_tau_gain)
          .Add("t_opt_gain", g.t_opt_gain);
      candidates_json += (k == 0 ? "" : ", ") + row.ToString();
    }
    candidates_json += "]";
  }

  if (!FLAGS_json.empty()) {
    std::string out = json.ToString();
    out.pop_back();  // the closing brace
    out += ", \"anchors\": " + anchors_json + ", \"candidates\": " + candidates_json + "}\n";
    status = cairn::WriteFileAtomically(FLAGS_json, out);
    if (!status.ok()) return Fail(status);
  }
  return 0;
}
