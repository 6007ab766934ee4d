// cairn_bench_bounds: time and peak memory against input size for the paths whose naive forms
// are quadratic (docs/benchmarks.md, "Memory and time bounds"). Each (path, size) runs in its
// own child process, so its peak RSS is its own. Paths:
//   anchors1, anchors300  SelectAnchors (k = 1, 300) on an n-pose SE2 chain (the deepest
//                         elimination tree a connected graph has);
//   candidates            RankCandidateSets of one set of 0.6 n edges, each joining pose i to
//                         i + 2..51, on the chain (the 12,000 edges on 20,000 poses);
//   small_sets            RankCandidateSets of 2 n sets of one edge i -> i + 2..6 each (the
//                         lemma once per set: 40,000 sets at 20,000 poses);
//   evaluate              AssociateByTimestamp of two n-pose trajectories with a window of 1e9 s
//                         (every pair inside it), then ATE and RPE;
//   covariances           ComputeMarginalCovariances of every pose of a simulated Manhattan
//                         world of n poses, at its optimum (the optimization is not timed).
// Wall and CPU seconds cover the path alone, peak RSS the whole child (input included). The
// growth exponents per path are the least-squares slopes of log(wall) and log(CPU) on log(n).
// Each (path, size) runs --repeats times; the row is the run with the fastest wall time.
//
//   cairn_bench_bounds [--sizes=5000,10000,20000,40000] [--paths=...] [--json=PATH]
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <ctime>
#include <sstream>
#include <string>
#include <vector>

#include <gflags/gflags.h>

#include "cairn/analysis/anchor_selection.h"
#include "cairn/analysis/edge_weights.h"
#include "cairn/analysis/information_gain.h"
#include "cairn/cli/failure.h"
#include "cairn/cli/json_output.h"
#include "cairn/cli/list_flags.h"
#include "cairn/cli/markdown_table.h"
#include "cairn/cli/startup.h"
#include "cairn/cli/timers.h"
#include "cairn/core/graph_io.h"
#include "cairn/factors/builtin_factors.h"
#include "cairn/solvers/covariance.h"
#include "cairn/solvers/optimizer.h"
#include "cairn/toolkit/simulation.h"
#include "cairn/toolkit/trajectory.h"
#include "cairn/toolkit/trajectory_evaluation.h"

DEFINE_string(sizes, "5000,10000,20000,40000", "poses per input");
DEFINE_string(paths, "anchors1,anchors300,candidates,small_sets,evaluate,covariances",
              "which paths to measure");
DEFINE_int32(repeats, 3, "children per (path, size); the fastest wall time is reported");
DEFINE_string(json, "", "write every row and the exponents as JSON to this path");

namespace {

using cairn::Status;

double ProcessCpuSeconds() {
  timespec t;
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
  return t.tv_sec + 1e-9 * t.tv_nsec;
}

// An n-pose SE2 chain along x, unit steps, information diag(100, 100, 1000).
Status Chain(int n, cairn::PoseGraph* graph) {
  std::ostringstream text;
  for (int i = 0; i < n; ++i) text << "VERTEX_SE2 " << i << " " << i << " 0 0\n";
  for (int i = 0; i + 1 < n; ++i)
    text << "EDGE_SE2 " << i << " " << i + 1 << " 1 0 0 100 0 0 100 0 1000\n";
  std::istringstream in(text.str());
  return cairn::ReadGraphFromStream(in, "chain", cairn::GraphFormat::kG2o, cairn::ReadOptions(),
                                    graph, nullptr);
}

cairn::Trajectory Stamped(int n, double offset) {
  cairn::Trajectory trajectory;
  for (int i = 0; i < n; ++i) {
    cairn::StampedPose pose;
    pose.timestamp = 0.1 * i + offset;
    pose.id = i;
    pose.pose.t = Eigen::Vector3d(0.5 * i, std::sin(0.01 * i) + offset, 0.0);
    trajectory.poses.push_back(pose);
  }
  return trajectory;
}

struct Measured {
  double wall = 0.0;
  double cpu = 0.0;
  std::string detail;  // what the path returned, to check it did the work
};

// Builds the input of `path` at size n (untimed), then runs and times the path.
Status RunPath(const std::string& path, int n, Measured* out) {
  cairn::FactorRegistry registry;
  CAIRN_RETURN_IF_ERROR(cairn::RegisterBuiltinFactors(&registry));
  cairn::PoseGraph graph(&registry);
  cairn::cli::WallTimer wall;
  double cpu = 0.0;
  if (path == "anchors1" || path == "anchors300") {
    CAIRN_RETURN_IF_ERROR(Chain(n, &graph));
    cairn::GraphStructure structure;
    CAIRN_RETURN_IF_ERROR(
        cairn::BuildGraphStructure(graph, cairn::WeightRule::kGeometricMean, &structure));
    cairn::AnchorOptions options;
    options.count = path == "anchors1" ? 1 : 300;
    options.translation_weight = 100.0;
    options.rotation_weight = 1000.0;
    cairn::AnchorSelection selection;
    wall.Restart();
    cpu = ProcessCpuSeconds();
    CAIRN_RETURN_IF_ERROR(
        cairn::SelectAnchors(structure, options, cairn::AnchorMethod::kGreedy, &selection));
    out->detail = "last pick " + std::to_string(selection.picks.back().id);
  } else if (path == "candidates" || path == "small_sets") {
    CAIRN_RETURN_IF_ERROR(Chain(n, &graph));
    std::ostringstream text;
    // One named set of 0.6 n edges, or 2 n unnamed lines: a set of one edge each.
    const bool one_set = path == "candidates";
    if (one_set) text << "CANDIDATE short\n";
    unsigned state = 1;  // a fixed LCG: the same edges on every machine
    for (int k = 0; k < (one_set ? 6 * n / 10 : 2 * n); ++k) {
      state = state * 1664525u + 1013904223u;
      const int i = static_cast<int>(state % static_cast<unsigned>(n - 52));
      const int j = i + 2 + static_cast<int>((state >> 16) % (one_set ? 50 : 5));
      text << "EDGE_SE2 " << i << " " << j << " " << j - i << " 0 0 10 0 0 10 0 100\n";
    }
    std::istringstream in(text.str());
    std::vector<cairn::CandidateSet> sets;
    CAIRN_RETURN_IF_ERROR(cairn::ReadCandidateSetsFromStream(in, "candidates", graph, &sets));
    std::vector<cairn::InformationGain> ranked;
    wall.Restart();
    cpu = ProcessCpuSeconds();
    CAIRN_RETURN_IF_ERROR(
        cairn::RankCandidateSets(graph, sets, cairn::WeightRule::kGeometricMean, &ranked));
    out->detail = std::to_string(ranked.size()) + " sets, best D-opt gain " +
                  std::to_string(ranked[0].d_opt_gain);
  } else if (path == "evaluate") {
    const cairn::Trajectory groundtruth = Stamped(n, 0.0), estimate = Stamped(n, 0.003);
    wall.Restart();
    cpu = ProcessCpuSeconds();
    std::vector<cairn::PosePair> pairs;
    CAIRN_RETURN_IF_ERROR(cairn::AssociateByTimestamp(estimate, groundtruth, 1e9, &pairs));
    cairn::AteResult ate;
    CAIRN_RETURN_IF_ERROR(cairn::ComputeAte(pairs, cairn::AlignmentType::kSE3, &ate));
    cairn::RpeResult rpe;
    CAIRN_RETURN_IF_ERROR(cairn::ComputeRpe(pairs, 1, ate.alignment, &rpe));
    out->detail = std::to_string(pairs.size()) + " pairs";
  } else if (path == "covariances") {
    cairn::SimulationOptions simulation;
    simulation.world = cairn::World::kManhattan;
    simulation.pose_count = n;
    cairn::SimulatedGraph truth;
    CAIRN_RETURN_IF_ERROR(cairn::Simulate(simulation, &graph, &truth));
    cairn::OptimizerSummary summary;
    CAIRN_RETURN_IF_ERROR(cairn::Optimize(&graph, cairn::OptimizerOptions(), &summary));
    std::vector<cairn::VertexCovariance> covariances;
    cairn::CovarianceReport report;
    wall.Restart();
    cpu = ProcessCpuSeconds();
    CAIRN_RETURN_IF_ERROR(cairn::ComputeMarginalCovariances(graph, {}, cairn::CovarianceOptions(),
                                                            &covariances, &report));
    out->detail = std::to_string(covariances.size()) + " blocks, " +
                  std::to_string(report.factor_entries) + " factor entries (" + report.ordering +
                  ")";
  } else {
    return Status::InvalidArgument("--paths: unknown path '" + path + "'");
  }
  out->wall = wall.Seconds();
  out->cpu = ProcessCpuSeconds() - cpu;
  return Status::Ok();
}

struct Row {
  std::string path;
  int n = 0;
  Measured measured;
  double peak_rss_mb = 0.0;
  std::string error;
};

// Runs RunPath in a child process; its result comes back through a pipe, its peak RSS from wait4.
Row RunChild(const std::string& path, int n) {
  Row row;
  row.path = path;
  row.n = n;
  int pipe_ends[2];
  if (pipe(pipe_ends) != 0) {
    row.error = "pipe failed";
    return row;
  }
  std::fflush(stdout);
  const pid_t child = fork();
  if (child == 0) {
    close(pipe_ends[0]);
    Measured measured;
    const Status status = RunPath(path, n, &measured);
    const std::string message = status.ok()
                                    ? std::to_string(measured.wall) + " " +
                                          std::to_string(measured.cpu) + " " + measured.detail
                                    : "error " + status.message();
    const ssize_t written = write(pipe_ends[1], message.data(), message.size());
    _exit(written == static_cast<ssize_t>(message.size()) ? 0 : 1);
  }
  close(pipe_ends[1]);
  std::string message;
  char buffer[512];
  ssize_t got;
  while ((got = read(pipe_ends[0], buffer, sizeof(buffer))) > 0) message.append(buffer, got);
  close(pipe_ends[0]);
  int wait_status = 0;
  rusage usage{};
  wait4(child, &wait_status, 0, &usage);
  row.peak_rss_mb = usage.ru_maxrss / 1024.0;  // Linux: kilobytes
  if (!WIFEXITED(wait_status) || WEXITSTATUS(wait_status) != 0 || message.rfind("error ", 0) == 0) {
    row.error = message.empty()
                    ? "child died (signal " + std::to_string(WTERMSIG(wait_status)) + ")"
                    : message;
    return row;
  }
  std::istringstream fields(message);
  fields >> row.measured.wall >> row.measured.cpu;
  std::getline(fields >> std::ws, row.measured.detail);
  return row;
}

// Least-squares slope of log(seconds) on log(n) over a path's rows (`seconds`: wall or cpu).
double GrowthExponent(const std::vector<Row>& rows, const std::string& path,
                      double Measured::*seconds) {
  double sx = 0, sy = 0, sxx = 0, sxy = 0;
  int count = 0;
  for (const Row& row : rows) {
    if (row.path != path || !row.error.empty() || row.measured.*seconds <= 0.0) continue;
    const double x = std::log(row.n), y = std::log(row.measured.*seconds);
    sx += x;
    sy += y;
    sxx += x * x;
    sxy += x * y;
    ++count;
  }
  if (count < 2) return std::nan("");
  return (count * sxy - sx * sy) / (count * sxx - sx * sx);
}

int Main(int argc, char** argv) {
  cairn::cli::Start("time and peak RSS against size: cairn_bench_bounds [--sizes=...]", &argc,
                    &argv);
  std::vector<int64_t> sizes;
  cairn::cli::ExitIfError(cairn::cli::ParseIntegerList("sizes", FLAGS_sizes, &sizes));
  for (int64_t n : sizes) {
    if (n < 100 || n > 10'000'000) return cairn::cli::Fail("--sizes: each in [100, 1e7]");
  }
  if (FLAGS_repeats < 1) return cairn::cli::Fail("--repeats must be >= 1");
  const std::vector<std::string> paths = cairn::cli::SplitList(FLAGS_paths);
  std::vector<Row> rows;
  cairn::cli::PrintMarkdownHeader({"path", "n", "wall s", "CPU s", "peak RSS MB", "result"});
  for (const std::string& path : paths) {
    for (int64_t n : sizes) {
      Row row = RunChild(path, static_cast<int>(n));
      for (int r = 1; r < FLAGS_repeats && row.error.empty(); ++r) {
        const Row again = RunChild(path, static_cast<int>(n));
        if (!again.error.empty() || again.measured.wall < row.measured.wall) row = again;
      }
      rows.push_back(row);
      std::printf("| %s | %d | %.3f | %.3f | %.1f | %s |\n", path.c_str(), row.n, row.measured.wall,
                  row.measured.cpu, row.peak_rss_mb,
                  row.error.empty() ? row.measured.detail.c_str() : row.error.c_str());
      std::fflush(stdout);
    }
  }
  std::printf("\n");
  cairn::cli::PrintMarkdownHeader({"path", "exponent of wall time in n", "of CPU time"});
  // "converged" (cli/json_output.h): no iterative solve is measured (the covariance path's
  // Optimize only makes its input).
  cairn::cli::Json json = {
      {"converged", true}, {"rows", cairn::cli::Json::array()}, {"exponents", {}}};
  for (const Row& row : rows) {
    json["rows"].push_back({{"path", row.path},
                            {"n", row.n},
                            {"wall_seconds", row.measured.wall},
                            {"cpu_seconds", row.measured.cpu},
                            {"peak_rss_mb", row.peak_rss_mb},
                            {"result", row.measured.detail},
                            {"error", row.error}});
  }
  const auto number = [](double x) {
    return std::isfinite(x) ? cairn::cli::Json(x) : cairn::cli::Json();
  };
  for (const std::string& path : paths) {
    const double wall = GrowthExponent(rows, path, &Measured::wall);
    const double cpu = GrowthExponent(rows, path, &Measured::cpu);
    std::printf("| %s | %.2f | %.2f |\n", path.c_str(), wall, cpu);
    json["exponents"][path] = {{"wall", number(wall)}, {"cpu", number(cpu)}};
  }
  cairn::cli::ExitIfError(cairn::cli::WriteJson(FLAGS_json, json));
  return 0;
}

}  // namespace

int main(int argc, char** argv) { return cairn::cli::RunGuarded(Main, argc, argv); }
