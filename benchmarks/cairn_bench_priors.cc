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
//                      [--gap_poses=300] [--incremental_poses=100] [--segment_poses=500] [--json=...]
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <random>
#include <string>
#include <vector>

#include <gflags/gflags.h>
#include <glog/logging.h>

#include "benchmarks/peak_memory.h"
#include "cairn/core/atomic_file.h"
#include "cairn/toolkit/json_writer.h"
#include "cairn/toolkit/openmp_thread_limit.h"
#include "cairn/solvers/optimizer.h"
#include "cairn/toolkit/simulation.h"
#include "cairn/toolkit/trajectory.h"
#include "cairn/toolkit/trajectory_evaluation.h"
#include "cairn/factors/builtin_factors.h"
#include "cairn/factors/position_prior.h"

DEFINE_int64(poses, 5000, "poses of the corridor");
DEFINE_double(scale, 1.0, "metres per odometry step");
DEFINE_double(translation_sigma, 0.05, "odometry noise, metres per axis per step");
DEFINE_double(rotation_sigma, 0.01, "odometry noise, radians per step");
DEFINE_int32(prior_every, 10, "a position prior on every k-th pose (outside the gaps)");
DEFINE_double(prior_sigma, 1.0, "position prior noise, metres per axis");
DEFINE_int32(covered_poses, 700, "poses with priors in each period (half before, half after its gap)");
DEFINE_int32(gap_poses, 300, "poses without priors in the middle of each period (0: no gaps)");
DEFINE_int32(incremental_poses, 100, "the online run optimizes after every this many new poses");
DEFINE_int32(segment_poses, 500, "poses per row of the prefix and segment tables");
DEFINE_uint32(seed, 1, "simulation seed (the prior noise uses seed + 1)");
DEFINE_int32(max_iterations, 200, "solver iteration cap per optimization");
DEFINE_string(json, "", "write the runs, prefix and segment rows as JSON to this path");

namespace {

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
  std::string termination;   // of the last optimization
  std::vector<cairn::PosePair> pairs;
  std::vector<double> aligned;    // after SE3 alignment of the whole trajectory
  std::vector<double> unaligned;  // as estimated
};

cairn::Status Validate() {
  if (FLAGS_poses < 10) return cairn::Status::InvalidArgument("--poses must be >= 10");
  if (FLAGS_prior_every < 1) return cairn::Status::InvalidArgument("--prior_every must be >= 1");
  if (!(FLAGS_prior_sigma > 0.0)) return cairn::Status::InvalidArgument("--prior_sigma must be positive");
  if (FLAGS_covered_poses < 1 || FLAGS_gap_poses < 0) {
    return cairn::Status::InvalidArgument("--covered_poses must be >= 1 and --gap_poses >= 0");
  }
  if (FLAGS_incremental_poses < 1) return cairn::Status::InvalidArgument("--incremental_poses must be >= 1");
  if (FLAGS_segment_poses < 3) return cairn::Status::InvalidArgument("--segment_poses must be >= 3");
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
cairn::Status AddPriors(const cairn::SimulatedGraph& truth, cairn::PoseGraph* graph, std::vector<bool>* has_prior) {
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
}

// Optimizes `graph` (vertex ids 0..n-1 in trajectory order, odometry factor i joining i and
// i + 1) online: after every `step` poses, the subgraph of the poses so far and the factors
// among them, new poses predicted from the last optimized one through the odometry.
cairn::Status OptimizeOnline(const cairn::OptimizerOptions& options, const cairn::SimulatedGraph& truth,
                             int step, cairn::PoseGraph* graph, Run* run) {
  const size_t n = truth.ids.size();
  std::vector<Estimate> estimate(n);
  for (size_t i = 0; i < n; ++i) estimate[i] = graph->FindVertex(truth.ids[i])->estimate;
  const cairn::FactorType* odometry = graph->registry().Find(graph->factors()[0].tag);
  size_t done = 1;  // poses with a settled estimate (the first is where the run starts)
  while (done < n) {
    const size_t count = std::min(n, done + step);
    for (size_t i = done; i < count; ++i) {
      odometry->predict_forward(graph->factors()[i - 1], estimate[i - 1].data(), estimate[i].data());
    }
    cairn::PoseGraph prefix(&graph->registry());
    for (size_t i = 0; i < count; ++i) {
      CAIRN_RETURN_IF_ERROR(prefix.AddVertex(truth.ids[i], graph->vertices()[i].tag, estimate[i].data()));
    }
    for (const cairn::Factor& factor : graph->factors()) {
      const bool inside = std::all_of(factor.vertices.begin(), factor.vertices.end(),
                                      [count](cairn::VertexId id) { return id < static_cast<cairn::VertexId>(count); });
      if (inside) CAIRN_RETURN_IF_ERROR(prefix.AddFactor(factor));
    }
    cairn::OptimizerSummary summary;
    CAIRN_RETURN_IF_ERROR(cairn::Optimize(&prefix, options, &summary));
    Accumulate(summary, run);
    for (size_t i = 0; i < count; ++i) estimate[i] = prefix.FindVertex(truth.ids[i])->estimate;
    done = count;
  }
  for (size_t i = 0; i < n; ++i) CAIRN_RETURN_IF_ERROR(graph->SetEstimate(truth.ids[i], estimate[i].data()));
  return cairn::Status::Ok();
}

cairn::Status Evaluate(const cairn::PoseGraph& estimate, const cairn::PoseGraph& truth, Run* run) {
  CAIRN_RETURN_IF_ERROR(cairn::AssociateById(cairn::TrajectoryFromGraph(estimate),
                                             cairn::TrajectoryFromGraph(truth), &run->pairs));
  cairn::AteResult aligned, unaligned;
  CAIRN_RETURN_IF_ERROR(cairn::ComputeAte(run->pairs, cairn::AlignmentType::kSE3, &aligned));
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

std::string JoinRows(const std::vector<std::string>& rows) {
  std::string out;
  for (size_t i = 0; i < rows.size(); ++i) out += "    " + rows[i] + (i + 1 < rows.size() ? ",\n" : "\n");
  return out;
}

}  // namespace

int main(int argc, char** argv) {
  cairn::ReexecWithOpenMpThreadLimit(argv);
  gflags::SetUsageMessage("position priors on a loop-free corridor: cairn_bench_priors [--poses=5000]");
  gflags::ParseCommandLineFlags(&argc, &argv, true);
  google::InitGoogleLogging(argv[0]);
  FLAGS_logtostderr = true;
  const auto fail = [](const cairn::Status& status) {
    std::fprintf(stderr, "cairn_bench_priors: %s\n", status.message().c_str());
    return 1;
  };
  cairn::Status status = Validate();
  if (!status.ok()) return fail(status);

  cairn::FactorRegistry registry;
  status = cairn::RegisterBuiltinFactors(&registry);
  if (!status.ok()) return fail(status);
  cairn::SimulationOptions simulation;
  simulation.world = cairn::World::kCorridor;
  simulation.pose_count = FLAGS_poses;
  simulation.scale = FLAGS_scale;
  simulation.translation_sigma = FLAGS_translation_sigma;
  simulation.rotation_sigma = FLAGS_rotation_sigma;
  simulation.seed = FLAGS_seed;
  cairn::PoseGraph odometry(&registry), truth_graph(&registry);
  cairn::SimulatedGraph truth;
  status = cairn::Simulate(simulation, &odometry, &truth);
  if (status.ok()) status = cairn::GroundTruthGraph(truth, &registry, &truth_graph);
  if (!status.ok()) return fail(status);
  cairn::PoseGraph online = odometry;
  std::vector<bool> has_prior;
  status = AddPriors(truth, &online, &has_prior);
  if (!status.ok()) return fail(status);
  cairn::PoseGraph batch = online;
  const int prior_count = static_cast<int>(std::count(has_prior.begin(), has_prior.end(), true));

  // Distance travelled along the true path to each pose, metres.
  const size_t n = truth.ids.size();
  std::vector<double> distance(n, 0.0);
  for (size_t i = 1; i < n; ++i) {
    distance[i] = distance[i - 1] + std::hypot(truth.ground_truth[i][0] - truth.ground_truth[i - 1][0],
                                               truth.ground_truth[i][1] - truth.ground_truth[i - 1][1]);
  }

  cairn::OptimizerOptions options;
  options.max_iterations = FLAGS_max_iterations;
  Run runs[3];
  runs[0].name = "no_priors";
  runs[1].name = "priors";
  runs[2].name = "priors_batch";
  cairn::OptimizerSummary summary;
  status = cairn::Optimize(&odometry, options, &summary);
  if (status.ok()) {
    Accumulate(summary, &runs[0]);
    status = OptimizeOnline(options, truth, FLAGS_incremental_poses, &online, &runs[1]);
  }
  if (status.ok()) status = cairn::Optimize(&batch, options, &summary);
  if (status.ok()) {
    Accumulate(summary, &runs[2]);
    status = Evaluate(odometry, truth_graph, &runs[0]);
  }
  if (status.ok()) status = Evaluate(online, truth_graph, &runs[1]);
  if (status.ok()) status = Evaluate(batch, truth_graph, &runs[2]);
  if (!status.ok()) return fail(status);

  std::printf("corridor: %zu poses, %.0f m, %zu odometry edges (sigma %.3g m, %.3g rad per step), no loop "
              "closures; %d position priors (every %d-th pose, sigma %.3g m; in every %d poses, the middle %d "
              "without); online run optimized every %d poses; seed %u\n\n",
              n, distance.back(), truth.odometry_factors, FLAGS_translation_sigma, FLAGS_rotation_sigma,
              prior_count, FLAGS_prior_every, FLAGS_prior_sigma, FLAGS_covered_poses + FLAGS_gap_poses,
              FLAGS_gap_poses, FLAGS_incremental_poses, FLAGS_seed);
  std::printf("| run | final chi2 | optimizations | iterations | solve s | constant vertices | ATE rmse m "
              "(SE3-aligned) | ATE rmse m (unaligned) | max error m (unaligned) | rmse / max m where priors | "
              "rmse / max m in gaps | termination |\n");
  std::printf("|---|---|---|---|---|---|---|---|---|---|---|---|\n");
  std::vector<std::string> json_runs;
  for (const Run& run : runs) {
    double covered_rmse, covered_max, gap_rmse, gap_max;
    SplitByCoverage(run.unaligned, false, &covered_rmse, &covered_max);
    SplitByCoverage(run.unaligned, true, &gap_rmse, &gap_max);
    std::printf("| %s | %.6g | %d | %d | %.3f | %zu | %.3f | %.3f | %.3f | %.3f / %.3f | %.3f / %.3f | %s |\n",
                run.name.c_str(), run.final_chi2, run.optimizations, run.iterations, run.solve_seconds,
                run.constant_vertices, Rmse(run.aligned, 0, n), Rmse(run.unaligned, 0, n),
                Max(run.unaligned, 0, n), covered_rmse, covered_max, gap_rmse, gap_max, run.termination.c_str());
    cairn::JsonObject json;
    json.Add("run", run.name)
        .Add("poses", static_cast<int>(n))
        .Add("distance_m", distance.back())
        .Add("priors", run.name == "no_priors" ? 0 : prior_count)
        .Add("prior_every", FLAGS_prior_every)
        .Add("prior_sigma_m", FLAGS_prior_sigma)
        .Add("covered_poses", FLAGS_covered_poses)
        .Add("gap_poses", FLAGS_gap_poses)
        .Add("incremental_poses", FLAGS_incremental_poses)
        .Add("translation_sigma", FLAGS_translation_sigma)
        .Add("rotation_sigma", FLAGS_rotation_sigma)
        .Add("seed", static_cast<int>(FLAGS_seed))
        .Add("final_chi2", run.final_chi2)
        .Add("optimizations", run.optimizations)
        .Add("iterations", run.iterations)
        .Add("solve_seconds", run.solve_seconds)
        .Add("constant_vertices", static_cast<int>(run.constant_vertices))
        .Add("ate_rmse_aligned_m", Rmse(run.aligned, 0, n))
        .Add("ate_rmse_unaligned_m", Rmse(run.unaligned, 0, n))
        .Add("max_error_unaligned_m", Max(run.unaligned, 0, n))
        .Add("covered_rmse_m", covered_rmse)
        .Add("covered_max_m", covered_max)
        .Add("gap_rmse_m", gap_rmse)
        .Add("gap_max_m", gap_max)
        .Add("termination", run.termination);
    json_runs.push_back(json.ToString());
  }

  // ATE of growing prefixes: the error after travelling that far.
  std::printf("\n| first poses | distance m | no priors ATE rmse m (SE3-aligned) | no priors ATE rmse m (unaligned) "
              "| priors ATE rmse m | priors max error m | priors_batch ATE rmse m |\n");
  std::printf("|---|---|---|---|---|---|---|\n");
  std::vector<std::string> json_prefixes;
  for (size_t count = std::min<size_t>(n, FLAGS_segment_poses);; count = std::min<size_t>(n, count + FLAGS_segment_poses)) {
    double no_aligned = 0.0, no_unaligned = 0.0, with = 0.0, with_batch = 0.0;
    status = PrefixAte(runs[0], count, cairn::AlignmentType::kSE3, &no_aligned);
    if (status.ok()) status = PrefixAte(runs[0], count, cairn::AlignmentType::kNone, &no_unaligned);
    if (status.ok()) status = PrefixAte(runs[1], count, cairn::AlignmentType::kNone, &with);
    if (status.ok()) status = PrefixAte(runs[2], count, cairn::AlignmentType::kNone, &with_batch);
    if (!status.ok()) return fail(status);
    const double with_max = Max(runs[1].unaligned, 0, count);
    std::printf("| %zu | %.0f | %.3f | %.3f | %.3f | %.3f | %.3f |\n", count, distance[count - 1], no_aligned,
                no_unaligned, with, with_max, with_batch);
    cairn::JsonObject row;
    row.Add("poses", static_cast<int>(count))
        .Add("distance_m", distance[count - 1])
        .Add("no_priors_ate_aligned_m", no_aligned)
        .Add("no_priors_ate_unaligned_m", no_unaligned)
        .Add("priors_ate_m", with)
        .Add("priors_max_m", with_max)
        .Add("priors_batch_ate_m", with_batch);
    json_prefixes.push_back(row.ToString());
    if (count == n) break;
  }

  // Error along the trajectory, segment by segment (unaligned: every run in its own frame).
  std::printf("\n| poses | distance m | priors | no priors rmse m (unaligned) | priors rmse m | priors max m | "
              "priors_batch rmse m |\n");
  std::printf("|---|---|---|---|---|---|---|\n");
  std::vector<std::string> json_segments;
  for (size_t begin = 0; begin < n; begin += FLAGS_segment_poses) {
    const size_t end = std::min<size_t>(n, begin + FLAGS_segment_poses);
    const int priors = static_cast<int>(std::count(has_prior.begin() + begin, has_prior.begin() + end, true));
    const double no_unaligned = Rmse(runs[0].unaligned, begin, end);
    const double with = Rmse(runs[1].unaligned, begin, end);
    const double with_max = Max(runs[1].unaligned, begin, end);
    const double with_batch = Rmse(runs[2].unaligned, begin, end);
    std::printf("| %zu-%zu | %.0f-%.0f | %d | %.3f | %.3f | %.3f | %.3f |\n", begin, end - 1, distance[begin],
                distance[end - 1], priors, no_unaligned, with, with_max, with_batch);
    cairn::JsonObject row;
    row.Add("first_pose", static_cast<int>(begin))
        .Add("last_pose", static_cast<int>(end - 1))
        .Add("distance_begin_m", distance[begin])
        .Add("distance_end_m", distance[end - 1])
        .Add("priors", priors)
        .Add("no_priors_rmse_unaligned_m", no_unaligned)
        .Add("priors_rmse_m", with)
        .Add("priors_max_m", with_max)
        .Add("priors_batch_rmse_m", with_batch);
    json_segments.push_back(row.ToString());
  }
  std::printf("peak RSS %.1f MB\n", cairn::internal::PeakRssMegabytes());

  if (!FLAGS_json.empty()) {
    const std::string out = "{\n  \"runs\": [\n" + JoinRows(json_runs) + "  ],\n  \"prefixes\": [\n" +
                            JoinRows(json_prefixes) + "  ],\n  \"segments\": [\n" + JoinRows(json_segments) + "  ]\n}\n";
    status = cairn::WriteFileAtomically(FLAGS_json, out);
    if (!status.ok()) return fail(status);
  }
  return 0;
}
