// cairn_bench_priors: global consistency from absolute position priors without loop closures
// (Kuemmerle et al., aerial-image priors). One simulated corridor (cairn_simulate's loop-free
// zigzag, SE2) with drifting odometry is optimized in this process
//   no_priors    odometry only: its optimum is dead reckoning from the true first pose;
//   priors       with noisy position priors (EDGE_PRIOR_SE2_XY: true position + Gaussian noise
//                of --prior_sigma per axis, information 1/sigma^2 I) on every --prior_every-th
//                pose, except in stretches without priors (as indoors or under trees): in every
//                period of --covered_poses + --gap_poses poses, the middle --gap_poses have none,
//                so every gap has priors on both sides. Optimized online, as the paper's robot
//                does: every --incremental_poses poses the graph so far is optimized, new poses
//                start from the last optimized one composed with the odometry;
//   priors_batch the same graph optimized once from dead reckoning (kilometres of drift: a poor
//                start, where Levenberg-Marquardt can end in a local minimum).
// It prints the ATE of every run over the whole trajectory, over growing prefixes (the first
// 500, 1000, ... poses) and per segment of distance travelled. Without priors the ATE is shown
// after a rigid (SE3) alignment of the evaluated poses, the benefit of the doubt, and unaligned
// (the frame of the true first pose, where the estimate starts); with priors the frame is the
// priors' and the ATE is unaligned.
//
//   cairn_bench_priors [--poses=5000] [--prior_every=10] [--prior_sigma=1] [--covered_poses=700]
//                      [--gap_poses=300] [--incremental_poses=100] [--segment_poses=500]
//                      [--json=...]
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <random>
#include <string>
#include <vector>

#include <gflags/gflags.h>

#include "benchmarks/graph_ate.h"
#include "cairn/cli/failure.h"
#include "cairn/cli/json_output.h"
#include "cairn/cli/markdown_table.h"
#include "cairn/cli/peak_memory.h"
#include "cairn/cli/startup.h"
#include "cairn/factors/builtin_factors.h"
#include "cairn/factors/position_prior.h"
#include "cairn/solvers/optimizer.h"
#include "cairn/toolkit/simulation.h"

DEFINE_int64(poses, 5000, "poses of the corridor");
DEFINE_double(scale, 1.0, "metres per odometry step");
DEFINE_double(translation_sigma, 0.05, "odometry noise, metres per axis per step");
DEFINE_double(rotation_sigma, 0.01, "odometry noise, radians per step");
DEFINE_int32(prior_every, 10, "a position prior on every k-th pose (outside the gaps)");
DEFINE_double(prior_sigma, 1.0, "position prior noise, metres per axis");
DEFINE_int32(covered_poses, 700,
             "poses with priors in each period (half before, half after its gap)");
DEFINE_int32(gap_poses, 300, "poses without priors in the middle of each period (0: no gaps)");
DEFINE_int32(incremental_poses, 100, "the online run optimizes after every this many new poses");
DEFINE_int32(segment_poses, 500, "poses per row of the prefix and segment tables");
DEFINE_uint32(seed, 1, "simulation seed (the prior noise uses seed + 1)");
DEFINE_int32(max_iterations, 200, "solver iteration cap per optimization");
DEFINE_string(json, "", "write the runs, prefix and segment rows as JSON to this path");

namespace {

using cairn::cli::Json;
using Estimate = std::array<double, cairn::kMaxVertexAmbientSize>;

// One run: solver totals, the estimate paired with the truth, per-pose errors (metres,
// trajectory order).
struct Run {
  std::string name;
  double final_chi2 = 0.0;
  int optimizations = 0;
  int iterations = 0;        // summed over the optimizations
  double solve_seconds = 0;  // summed
  size_t constant_vertices = 0;
  std::string termination;  // of the last optimization
  bool converged = true;    // every optimization
  std::vector<cairn::PosePair> pairs;
  std::vector<double> aligned;    // after SE3 alignment of the whole trajectory
  std::vector<double> unaligned;  // as estimated
};

cairn::Status Validate() {
  if (FLAGS_poses < 10) return cairn::Status::InvalidArgument("--poses must be >= 10");
  if (FLAGS_prior_every < 1) return cairn::Status::InvalidArgument("--prior_every must be >= 1");
  if (!(FLAGS_prior_sigma > 0.0))
    return cairn::Status::InvalidArgument("--prior_sigma must be positive");
  if (FLAGS_covered_poses < 1 || FLAGS_gap_poses < 0) {
    return cairn::Status::InvalidArgument("--covered_poses must be >= 1 and --gap_poses >= 0");
  }
  if (FLAGS_incremental_poses < 1)
    return cairn::Status::InvalidArgument("--incremental_poses must be >= 1");
  if (FLAGS_segment_poses < 3)
    return cairn::Status::InvalidArgument("--segment_poses must be >= 3");
  return cairn::Status::Ok();
}

// True when pose `index` (trajectory order) lies in a stretch with priors: the gap is the middle
// of each period, [covered/2, covered/2 + gap).
bool Covered(int64_t index) {
  const int64_t phase = index % (FLAGS_covered_poses + FLAGS_gap_poses);
  const int64_t gap_begin = FLAGS_covered_poses / 2;
  return phase < gap_begin || phase >= gap_begin + FLAGS_gap_poses;
}

// Adds the position priors (ground truth + N(0, prior_sigma^2) per axis) and marks their poses.
cairn::Status AddPriors(const cairn::SimulatedGraph& truth, cairn::PoseGraph* graph,
                        std::vector<bool>* has_prior) {
  std::mt19937 rng(FLAGS_seed + 1);
  std::normal_distribution<double> noise(0.0, FLAGS_prior_sigma);
  has_prior->assign(truth.ids.size(), false);
  for (size_t i = 0; i < truth.ids.size(); ++i) {
    if (i % FLAGS_prior_every != 0 || !Covered(static_cast<int64_t>(i))) continue;
    cairn::Factor prior;
    prior.tag = cairn::kPositionPriorSE2Tag;
    prior.vertices = {truth.ids[i]};
    const double x = truth.ground_truth[i][0] + noise(rng);
    const double y = truth.ground_truth[i][1] + noise(rng);
    prior.measurement = {x, y};
    prior.information = Eigen::Matrix2d::Identity() / (FLAGS_prior_sigma * FLAGS_prior_sigma);
    CAIRN_RETURN_IF_ERROR(graph->AddFactor(prior));
    (*has_prior)[i] = true;
  }
  return cairn::Status::Ok();
}

void Accumulate(const cairn::OptimizerSummary& summary, Run* run) {
  ++run->optimizations;
  run->iterations += summary.iterations;
  run->solve_seconds += summary.solve_seconds;
  run->final_chi2 = summary.final_chi2;
  run->constant_vertices = summary.constant_vertices.size();
  run->termination = summary.termination;
  run->converged = run->converged && summary.converged;
}

// Optimizes `graph` (vertex ids 0..n-1 in trajectory order, odometry factor i joining i and
// i + 1) online: after every `step` poses, the subgraph of the poses so far and the factors
// among them, new poses predicted from the last optimized one through the odometry.
cairn::Status OptimizeOnline(const cairn::OptimizerOptions& options,
                             const cairn::SimulatedGraph& truth, int step, cairn::PoseGraph* graph,
                             Run* run) {
  const size_t n = truth.ids.size();
  std::vector<Estimate> estimate(n);
  for (size_t i = 0; i < n; ++i) estimate[i] = graph->FindVertex(truth.ids[i])->estimate;
  const cairn::FactorType* odometry = graph->registry().Find(graph->factors()[0].tag);
  size_t done = 1;  // poses with a settled estimate (the first is where the run starts)
  while (done < n) {
    const size_t count = std::min(n, done + step);
    for (size_t i = done; i < count; ++i) {
      odometry->predict_forward(graph->factors()[i - 1], estimate[i - 1].data(),
                                estimate[i].data());
    }
    cairn::PoseGraph prefix(&graph->registry());
    for (size_t i = 0; i < count; ++i) {
      CAIRN_RETURN_IF_ERROR(
          prefix.AddVertex(truth.ids[i], graph->vertices()[i].tag, estimate[i].data()));
    }
    for (const cairn::Factor& factor : graph->factors()) {
      const bool inside = std::all_of(
          factor.vertices.begin(), factor.vertices.end(),
          [count](cairn::VertexId id) { return id < static_cast<cairn::VertexId>(count); });
      if (inside) CAIRN_RETURN_IF_ERROR(prefix.AddFactor(factor));
    }
    cairn::OptimizerSummary summary;
    CAIRN_RETURN_IF_ERROR(cairn::Optimize(&prefix, options, &summary));
    Accumulate(summary, run);
    for (size_t i = 0; i < count; ++i) estimate[i] = prefix.FindVertex(truth.ids[i])->estimate;
    done = count;
  }
  for (size_t i = 0; i < n; ++i)
    CAIRN_RETURN_IF_ERROR(graph->SetEstimate(truth.ids[i], estimate[i].data()));
  return cairn::Status::Ok();
}

cairn::Status Evaluate(const cairn::PoseGraph& estimate, const cairn::PoseGraph& truth, Run* run) {
  cairn::AteResult aligned, unaligned;
  CAIRN_RETURN_IF_ERROR(cairn::internal::GraphAte(estimate, truth, cairn::AlignmentType::kSE3,
                                                  &aligned, &run->pairs));
  CAIRN_RETURN_IF_ERROR(cairn::ComputeAte(run->pairs, cairn::AlignmentType::kNone, &unaligned));
  run->aligned = aligned.errors;
  run->unaligned = unaligned.errors;
  return cairn::Status::Ok();
}

double Rmse(const std::vector<double>& errors, size_t begin, size_t end) {
  double sum = 0.0;
  for (size_t i = begin; i < end; ++i) sum += errors[i] * errors[i];
  return std::sqrt(sum / static_cast<double>(end - begin));
}

double Max(const std::vector<double>& errors, size_t begin, size_t end) {
  return *std::max_element(errors.begin() + begin, errors.begin() + end);
}

// ATE rmse of the run's first `count` poses, aligned (SE3, on those poses only) or not.
cairn::Status PrefixAte(const Run& run, size_t count, cairn::AlignmentType type, double* rmse) {
  const std::vector<cairn::PosePair> prefix(run.pairs.begin(), run.pairs.begin() + count);
  cairn::AteResult ate;
  CAIRN_RETURN_IF_ERROR(cairn::ComputeAte(prefix, type, &ate));
  *rmse = ate.statistics.rmse;
  return cairn::Status::Ok();
}

// Rmse and max of `errors` over the poses in stretches with priors (`in_gaps` false) or in the
// gaps; 0 when there are none.
void SplitByCoverage(const std::vector<double>& errors, bool in_gaps, double* rmse, double* max) {
  double sum = 0.0;
  size_t count = 0;
  *max = 0.0;
  for (size_t i = 0; i < errors.size(); ++i) {
    if (Covered(static_cast<int64_t>(i)) == in_gaps) continue;
    sum += errors[i] * errors[i];
    *max = std::max(*max, errors[i]);
    ++count;
  }
  *rmse = count == 0 ? 0.0 : std::sqrt(sum / static_cast<double>(count));
}

// The experiment: the corridor, which of its poses have priors, and the three runs on it.
struct Experiment {
  cairn::SimulatedGraph truth;
  std::vector<double> distance;  // travelled along the true path to each pose, metres
  std::vector<bool> has_prior;
  int prior_count = 0;
  Run runs[3];
};

// Simulates the corridor and optimizes it the three ways, each run evaluated against the truth.
cairn::Status RunExperiment(const cairn::FactorRegistry& registry, Experiment* experiment) {
  cairn::SimulationOptions simulation;
  simulation.world = cairn::World::kCorridor;
  simulation.pose_count = FLAGS_poses;
  simulation.scale = FLAGS_scale;
  simulation.translation_sigma = FLAGS_translation_sigma;
  simulation.rotation_sigma = FLAGS_rotation_sigma;
  simulation.seed = FLAGS_seed;
  const cairn::SimulatedGraph& truth = experiment->truth;
  cairn::PoseGraph odometry(&registry), truth_graph(&registry);
  CAIRN_RETURN_IF_ERROR(cairn::Simulate(simulation, &odometry, &experiment->truth));
  CAIRN_RETURN_IF_ERROR(cairn::GroundTruthGraph(truth, &registry, &truth_graph));
  cairn::PoseGraph online = odometry;
  CAIRN_RETURN_IF_ERROR(AddPriors(truth, &online, &experiment->has_prior));
  cairn::PoseGraph batch = online;
  const std::vector<bool>& has_prior = experiment->has_prior;
  experiment->prior_count = static_cast<int>(std::count(has_prior.begin(), has_prior.end(), true));
  const size_t n = truth.ids.size();
  experiment->distance.assign(n, 0.0);
  for (size_t i = 1; i < n; ++i) {
    experiment->distance[i] = experiment->distance[i - 1] +
                              std::hypot(truth.ground_truth[i][0] - truth.ground_truth[i - 1][0],
                                         truth.ground_truth[i][1] - truth.ground_truth[i - 1][1]);
  }

  cairn::OptimizerOptions options = cairn::OptimizerOptions::FromEstimates();
  options.max_iterations = FLAGS_max_iterations;
  Run* runs = experiment->runs;
  runs[0].name = "no_priors";
  runs[1].name = "priors";
  runs[2].name = "priors_batch";
  cairn::OptimizerSummary summary;
  CAIRN_RETURN_IF_ERROR(cairn::Optimize(&odometry, options, &summary));
  Accumulate(summary, &runs[0]);
  CAIRN_RETURN_IF_ERROR(OptimizeOnline(options, truth, FLAGS_incremental_poses, &online, &runs[1]));
  CAIRN_RETURN_IF_ERROR(cairn::Optimize(&batch, options, &summary));
  Accumulate(summary, &runs[2]);
  CAIRN_RETURN_IF_ERROR(Evaluate(odometry, truth_graph, &runs[0]));
  CAIRN_RETURN_IF_ERROR(Evaluate(online, truth_graph, &runs[1]));
  return Evaluate(batch, truth_graph, &runs[2]);
}

// Each run over the whole trajectory, as a table and its JSON rows.
Json RunsTable(const Experiment& experiment) {
  cairn::cli::PrintMarkdownHeader(
      {"run", "final chi2", "optimizations", "iterations", "solve s", "constant vertices",
       "ATE rmse m (SE3-aligned)", "ATE rmse m (unaligned)", "max error m (unaligned)",
       "rmse / max m where priors", "rmse / max m in gaps", "termination"});
  const size_t n = experiment.truth.ids.size();
  Json rows = Json::array();
  for (const Run& run : experiment.runs) {
    double covered_rmse, covered_max, gap_rmse, gap_max;
    SplitByCoverage(run.unaligned, false, &covered_rmse, &covered_max);
    SplitByCoverage(run.unaligned, true, &gap_rmse, &gap_max);
    const double aligned_rmse = Rmse(run.aligned, 0, n), unaligned_rmse = Rmse(run.unaligned, 0, n);
    const double unaligned_max = Max(run.unaligned, 0, n);
    std::printf(
        "| %s | %.6g | %d | %d | %.3f | %zu | %.3f | %.3f | %.3f | %.3f / %.3f | %.3f / %.3f | %s |"
        "\n",
        run.name.c_str(), run.final_chi2, run.optimizations, run.iterations, run.solve_seconds,
        run.constant_vertices, aligned_rmse, unaligned_rmse, unaligned_max, covered_rmse,
        covered_max, gap_rmse, gap_max, run.termination.c_str());
    Json row = {{"run", run.name},
                {"poses", n},
                {"distance_m", experiment.distance.back()},
                {"priors", run.name == "no_priors" ? 0 : experiment.prior_count},
                {"prior_every", FLAGS_prior_every},
                {"prior_sigma_m", FLAGS_prior_sigma},
                {"covered_poses", FLAGS_covered_poses},
                {"gap_poses", FLAGS_gap_poses},
                {"incremental_poses", FLAGS_incremental_poses},
                {"translation_sigma", FLAGS_translation_sigma},
                {"rotation_sigma", FLAGS_rotation_sigma},
                {"seed", FLAGS_seed}};
    row.update(CAIRN_CLI_JSON_OF(run, final_chi2, optimizations, iterations, solve_seconds,
                                 constant_vertices));
    row.update({{"ate_rmse_aligned_m", aligned_rmse},
                {"ate_rmse_unaligned_m", unaligned_rmse},
                {"max_error_unaligned_m", unaligned_max},
                {"covered_rmse_m", covered_rmse},
                {"covered_max_m", covered_max},
                {"gap_rmse_m", gap_rmse},
                {"gap_max_m", gap_max},
                {"termination", run.termination},
                {"converged", run.converged}});
    rows.push_back(row);
  }
  return rows;
}

// ATE of growing prefixes (the error after travelling that far), as a table and its JSON rows.
cairn::Status PrefixTable(const Experiment& experiment, Json* rows) {
  std::printf("\n");
  cairn::cli::PrintMarkdownHeader({"first poses", "distance m",
                                   "no priors ATE rmse m (SE3-aligned)",
                                   "no priors ATE rmse m (unaligned)", "priors ATE rmse m",
                                   "priors max error m", "priors_batch ATE rmse m"});
  const size_t n = experiment.truth.ids.size();
  const Run* runs = experiment.runs;
  *rows = Json::array();
  for (size_t count = std::min<size_t>(n, FLAGS_segment_poses);;
       count = std::min<size_t>(n, count + FLAGS_segment_poses)) {
    double no_aligned = 0.0, no_unaligned = 0.0, with = 0.0, with_batch = 0.0;
    CAIRN_RETURN_IF_ERROR(PrefixAte(runs[0], count, cairn::AlignmentType::kSE3, &no_aligned));
    CAIRN_RETURN_IF_ERROR(PrefixAte(runs[0], count, cairn::AlignmentType::kNone, &no_unaligned));
    CAIRN_RETURN_IF_ERROR(PrefixAte(runs[1], count, cairn::AlignmentType::kNone, &with));
    CAIRN_RETURN_IF_ERROR(PrefixAte(runs[2], count, cairn::AlignmentType::kNone, &with_batch));
    const double with_max = Max(runs[1].unaligned, 0, count);
    const double distance = experiment.distance[count - 1];
    std::printf("| %zu | %.0f | %.3f | %.3f | %.3f | %.3f | %.3f |\n", count, distance, no_aligned,
                no_unaligned, with, with_max, with_batch);
    rows->push_back({{"poses", count},
                     {"distance_m", distance},
                     {"no_priors_ate_aligned_m", no_aligned},
                     {"no_priors_ate_unaligned_m", no_unaligned},
                     {"priors_ate_m", with},
                     {"priors_max_m", with_max},
                     {"priors_batch_ate_m", with_batch}});
    if (count == n) break;
  }
  return cairn::Status::Ok();
}

// The error along the trajectory, segment by segment (unaligned: every run in its own frame), as
// a table and its JSON rows.
Json SegmentTable(const Experiment& experiment) {
  std::printf("\n");
  cairn::cli::PrintMarkdownHeader({"poses", "distance m", "priors", "no priors rmse m (unaligned)",
                                   "priors rmse m", "priors max m", "priors_batch rmse m"});
  const size_t n = experiment.truth.ids.size();
  const Run* runs = experiment.runs;
  const std::vector<bool>& has_prior = experiment.has_prior;
  const std::vector<double>& distance = experiment.distance;
  Json rows = Json::array();
  for (size_t begin = 0; begin < n; begin += FLAGS_segment_poses) {
    const size_t end = std::min<size_t>(n, begin + FLAGS_segment_poses);
    const int priors =
        static_cast<int>(std::count(has_prior.begin() + begin, has_prior.begin() + end, true));
    const double no_unaligned = Rmse(runs[0].unaligned, begin, end);
    const double with = Rmse(runs[1].unaligned, begin, end);
    const double with_max = Max(runs[1].unaligned, begin, end);
    const double with_batch = Rmse(runs[2].unaligned, begin, end);
    std::printf("| %zu-%zu | %.0f-%.0f | %d | %.3f | %.3f | %.3f | %.3f |\n", begin, end - 1,
                distance[begin], distance[end - 1], priors, no_unaligned, with, with_max,
                with_batch);
    rows.push_back({{"first_pose", begin},
                    {"last_pose", end - 1},
                    {"distance_begin_m", distance[begin]},
                    {"distance_end_m", distance[end - 1]},
                    {"priors", priors},
                    {"no_priors_rmse_unaligned_m", no_unaligned},
                    {"priors_rmse_m", with},
                    {"priors_max_m", with_max},
                    {"priors_batch_rmse_m", with_batch}});
  }
  return rows;
}

}  // namespace

int main(int argc, char** argv) {
  cairn::cli::Start("position priors on a loop-free corridor: cairn_bench_priors [--poses=5000]",
                    &argc, &argv);
  cairn::cli::ExitIfError(Validate());
  cairn::FactorRegistry registry;
  cairn::cli::ExitIfError(cairn::RegisterBuiltinFactors(&registry));
  Experiment experiment;
  cairn::cli::ExitIfError(RunExperiment(registry, &experiment));
  std::printf(
      "corridor: %zu poses, %.0f m, %zu odometry edges (sigma %.3g m, %.3g rad per step), no loop "
      "closures; %d position priors (every %d-th pose, sigma %.3g m; in every %d poses, the middle "
      "%d without); online run optimized every %d poses; seed %u\n\n",
      experiment.truth.ids.size(), experiment.distance.back(), experiment.truth.odometry_factors,
      FLAGS_translation_sigma, FLAGS_rotation_sigma, experiment.prior_count, FLAGS_prior_every,
      FLAGS_prior_sigma, FLAGS_covered_poses + FLAGS_gap_poses, FLAGS_gap_poses,
      FLAGS_incremental_poses, FLAGS_seed);
  bool converged = true;
  for (const Run& run : experiment.runs) converged = converged && run.converged;
  Json json = {{"converged", converged}, {"runs", RunsTable(experiment)}};
  cairn::cli::ExitIfError(PrefixTable(experiment, &json["prefixes"]));
  json["segments"] = SegmentTable(experiment);
  std::printf("peak RSS %.1f MB\n", cairn::cli::PeakRssMegabytes());
  cairn::cli::ExitIfError(cairn::cli::WriteJson(FLAGS_json, json));
  return 0;
}
