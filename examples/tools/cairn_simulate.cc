// cairn_simulate: writes a simulated pose graph with its ground truth.
//
//   cairn_simulate --world=garage --poses=2000 --rotation_sigma=0.02 --output=garage.g2o
//
// writes garage.g2o (the noisy graph, estimates = composed noisy odometry), garage_gt.g2o (the
// true poses as g2o vertices) and garage_gt.tum (the same as a TUM trajectory, timestamp = id).
// Deterministic for a seed.
#include <sys/stat.h>

#include <cstdio>
#include <string>

#include <gflags/gflags.h>

#include "cairn/cli/failure.h"
#include "cairn/cli/output_paths.h"
#include "cairn/cli/startup.h"
#include "cairn/core/graph_io.h"
#include "cairn/factors/builtin_factors.h"
#include "cairn/solvers/optimizer.h"
#include "cairn/toolkit/simulation.h"
#include "cairn/toolkit/trajectory.h"

DEFINE_string(world, "sphere", "sphere, grid3d, manhattan, corridor (loop-free) or garage");
DEFINE_int64(poses, 1000, "number of poses");
DEFINE_int32(poses_per_ring, 0, "sphere: poses per ring (0: sqrt of --poses)");
DEFINE_int32(levels, 3, "garage: floors");
DEFINE_double(scale, 0.0, "metres: sphere radius, else the step length (0: sphere 10, others 1)");
DEFINE_double(translation_sigma, cairn::SimulationOptions().translation_sigma, "metres per axis");
DEFINE_double(rotation_sigma, cairn::SimulationOptions().rotation_sigma, "radians per axis");
DEFINE_double(loop_probability, 1.0, "probability that each loop closure the world offers is kept");
DEFINE_double(outlier_ratio, 0.0, "fraction of the loop closures that are wrong, in [0, 1)");
DEFINE_int64(random_loop_closures, 0,
             "extra loop closures between random pose pairs (e.g. a few on the corridor)");
DEFINE_uint32(seed, 1, "random seed");
DEFINE_string(output, "simulated.g2o", "the noisy graph (g2o)");
DEFINE_string(groundtruth, "", "ground truth vertices (g2o); default: <output>_gt.g2o");
DEFINE_string(groundtruth_tum, "", "ground truth trajectory (TUM); default: <output>_gt.tum");

namespace {

using cairn::cli::Fail;

// "dir/name.g2o" + "_gt.tum" -> "dir/name_gt.tum".
std::string Sibling(const std::string& path, const std::string& suffix) {
  const size_t slash = path.find_last_of('/');
  const size_t dot = path.find_last_of('.');
  const bool has_extension =
      dot != std::string::npos && (slash == std::string::npos || dot > slash);
  return (has_extension ? path.substr(0, dot) : path) + suffix;
}

int Main(int argc, char** argv) {
  cairn::cli::Start(
      "simulate a pose graph with ground truth: cairn_simulate --world=NAME --output=FILE", &argc,
      &argv, cairn::cli::OpenMp::kAsIs);

  cairn::SimulationOptions options;
  cairn::Status status = cairn::ParseWorld(FLAGS_world, &options.world);
  if (!status.ok()) return Fail(status);
  options.pose_count = FLAGS_poses;
  options.poses_per_ring = FLAGS_poses_per_ring;
  options.levels = FLAGS_levels;
  options.scale = FLAGS_scale;
  options.translation_sigma = FLAGS_translation_sigma;
  options.rotation_sigma = FLAGS_rotation_sigma;
  options.loop_probability = FLAGS_loop_probability;
  options.outlier_ratio = FLAGS_outlier_ratio;
  options.random_loop_closures = FLAGS_random_loop_closures;
  options.seed = FLAGS_seed;
  if (FLAGS_output.empty()) return Fail(cairn::Status::InvalidArgument("--output is empty"));
  const std::string groundtruth =
      FLAGS_groundtruth.empty() ? Sibling(FLAGS_output, "_gt.g2o") : FLAGS_groundtruth;
  const std::string groundtruth_tum =
      FLAGS_groundtruth_tum.empty() ? Sibling(FLAGS_output, "_gt.tum") : FLAGS_groundtruth_tum;
  // Beside a device or pipe output (/dev/null) the default ground-truth names make no sense.
  struct stat output_info;
  if ((FLAGS_groundtruth.empty() || FLAGS_groundtruth_tum.empty()) &&
      ::stat(FLAGS_output.c_str(), &output_info) == 0 && !S_ISREG(output_info.st_mode)) {
    return Fail(cairn::Status::InvalidArgument(
        "--output=" + FLAGS_output +
        " is not a regular file: give --groundtruth and --groundtruth_tum explicitly"));
  }
  status = cairn::cli::CheckOutputs({{"output", FLAGS_output},
                                     {"groundtruth", groundtruth},
                                     {"groundtruth_tum", groundtruth_tum}});
  if (!status.ok()) return Fail(status);

  cairn::FactorRegistry registry;
  status = cairn::RegisterBuiltinFactors(&registry);
  if (!status.ok()) return Fail(status);
  cairn::PoseGraph graph(&registry), truth_graph(&registry);
  cairn::SimulatedGraph truth;
  status = cairn::Simulate(options, &graph, &truth);
  if (status.ok()) status = cairn::GroundTruthGraph(truth, &registry, &truth_graph);
  if (!status.ok()) return Fail(status);

  // chi2 of the odometry guess and of the true poses (about error_size * edges when the
  // information matches the noise).
  double initial_chi2 = 0.0, truth_chi2 = 0.0;
  cairn::PoseGraph at_truth = graph;
  for (size_t i = 0; i < truth.ids.size() && status.ok(); ++i) {
    status = at_truth.SetEstimate(truth.ids[i], truth.ground_truth[i].data());
  }
  if (status.ok()) status = cairn::ComputeChi2(graph, &initial_chi2);
  if (status.ok()) status = cairn::ComputeChi2(at_truth, &truth_chi2);
  // The three files or none (cairn/core/atomic_file.h).
  cairn::AtomicFileSet outputs;
  if (status.ok()) status = cairn::WriteG2o(graph, FLAGS_output, &outputs);
  if (status.ok()) status = cairn::WriteG2o(truth_graph, groundtruth, &outputs);
  if (status.ok())
    status = cairn::WriteTum(groundtruth_tum, cairn::TrajectoryFromGraph(truth_graph), &outputs);
  if (status.ok()) status = outputs.Commit();
  if (!status.ok()) return Fail(status);

  std::printf("world            %s (%s)\n", cairn::WorldName(options.world),
              cairn::IsPlanarWorld(options.world) ? "SE2" : "SE3");
  std::printf("seed             %u\n", options.seed);
  std::printf("poses            %zu\n", graph.vertices().size());
  std::printf("odometry edges   %zu\n", truth.odometry_factors);
  std::printf("loop closures    %zu\n", truth.loop_closures);
  std::printf("outliers         %zu\n", truth.outlier_factors.size());
  std::printf("noise            %g m, %g rad per axis\n", options.translation_sigma,
              options.rotation_sigma);
  std::printf("chi2 odometry    %.10g\n", initial_chi2);
  std::printf("chi2 truth       %.10g\n", truth_chi2);
  std::printf("graph            %s\n", FLAGS_output.c_str());
  std::printf("ground truth     %s, %s\n", groundtruth.c_str(), groundtruth_tum.c_str());
  return 0;
}

}  // namespace

int main(int argc, char** argv) { return cairn::cli::RunGuarded(Main, argc, argv); }
