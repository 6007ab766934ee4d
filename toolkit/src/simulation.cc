#include "cairn/toolkit/simulation.h"

#include <cmath>
#include <random>
#include <utility>

#include "cairn/core/enum_names.h"
#include "cairn/core/pose.h"
#include "cairn/core/text_fields.h"
#include "simulated_worlds.h"

namespace cairn {
namespace {

// Independent random streams of one seed.
enum Stream : uint32_t {
  kWalkStream = 1,
  kNoiseStream = 2,
  kLoopStream = 3,
  kOutlierStream = 4,
  kRandomLoopStream = 5
};

std::mt19937 Engine(uint32_t seed, Stream stream) {
  std::seed_seq sequence{seed, static_cast<uint32_t>(stream)};
  return std::mt19937(sequence);
}

Eigen::Quaterniond ExpRotation(const Eigen::Vector3d& axis_angle) {
  const double angle = axis_angle.norm();
  if (angle < 1e-12) return Eigen::Quaterniond::Identity();
  return Eigen::Quaterniond(Eigen::AngleAxisd(angle, axis_angle / angle));
}

SE2 ToSE2(const SE3& pose) {
  const Eigen::Matrix3d rotation = pose.q.toRotationMatrix();
  return SE2(pose.t.x(), pose.t.y(), std::atan2(rotation(1, 0), rotation(0, 0)));
}

// Makes the measurements of one kind of vertex: noisy relative poses and their information.
class MeasurementMaker {
 public:
  MeasurementMaker(const SimulationOptions& options, bool planar)
      : options_(options), planar_(planar), noise_(Engine(options.seed, kNoiseStream)) {
    const double t = 1.0 / (options.translation_sigma * options.translation_sigma);
    if (planar_) {
      information_ = Eigen::Vector3d(t, t, 1.0 / (options.rotation_sigma * options.rotation_sigma))
                         .asDiagonal();
    } else {
      // SE3 error coordinates [t, q.vec()]: q.vec() ~ angle / 2.
      const double half_angle_sigma = 0.5 * options.rotation_sigma;
      const double r = 1.0 / (half_angle_sigma * half_angle_sigma);
      Eigen::VectorXd diagonal(6);
      diagonal << t, t, t, r, r, r;
      information_ = diagonal.asDiagonal();
    }
  }

  const char* tag() const { return planar_ ? "EDGE_SE2" : "EDGE_SE3:QUAT"; }

  // The true relative pose from `from` to `to`, perturbed on the right.
  SE3 Noisy(const SE3& from, const SE3& to) {
    const double ts = options_.translation_sigma, rs = options_.rotation_sigma;
    if (planar_) {
      const SE2 truth = ToSE2(from).Between(ToSE2(to));
      const SE2 noisy = truth * SE2(Draw(ts), Draw(ts), Draw(rs));
      return Lift(noisy);
    }
    const SE3 perturbation(Eigen::Vector3d(Draw(ts), Draw(ts), Draw(ts)),
                           ExpRotation(Eigen::Vector3d(Draw(rs), Draw(rs), Draw(rs))));
    return from.Between(to) * perturbation;
  }

  Factor MakeFactor(VertexId a, VertexId b, const SE3& measurement) const {
    Factor factor;
    factor.tag = tag();
    factor.vertices = {a, b};
    if (planar_) {
      const SE2 z = ToSE2(measurement);
      factor.measurement = {z.t.x(), z.t.y(), z.theta};
    } else {
      factor.measurement.resize(7);
      measurement.ToArray(factor.measurement.data());
    }
    factor.information = information_;
    return factor;
  }

  static SE3 Lift(const SE2& pose) {
    return SE3(Eigen::Vector3d(pose.t.x(), pose.t.y(), 0.0),
               Eigen::Quaterniond(Eigen::AngleAxisd(pose.theta, Eigen::Vector3d::UnitZ())));
  }

 private:
  double Draw(double sigma) { return sigma * normal_(noise_); }

  const SimulationOptions& options_;
  const bool planar_;
  std::mt19937 noise_;
  std::normal_distribution<double> normal_{0.0, 1.0};
  Eigen::MatrixXd information_;
};

}  // namespace

constexpr internal::EnumName<World> kWorldNames[] = {{World::kSphere, "sphere"},
                                                     {World::kGrid3d, "grid3d"},
                                                     {World::kManhattan, "manhattan"},
                                                     {World::kCorridor, "corridor"},
                                                     {World::kGarage, "garage"}};

CAIRN_ENUM_NAME_FUNCTIONS(World, kWorldNames, "world", ParseWorld, WorldName)

bool IsPlanarWorld(World world) { return world == World::kManhattan || world == World::kCorridor; }

double SimulationOptions::ScaleOrDefault() const {
  if (scale != 0.0) return scale;
  return world == World::kSphere ? 10.0 : 1.0;
}

Status SimulationOptions::Validate() const {
  if (pose_count < 2 || pose_count > kMaxSimulatedPoses) {
    return Status::InvalidArgument("simulation needs 2 to " + std::to_string(kMaxSimulatedPoses) +
                                   " poses, got " + std::to_string(pose_count));
  }
  if (poses_per_ring < 0 || poses_per_ring == 1) {
    return Status::InvalidArgument("poses_per_ring must be 0 (automatic) or >= 2");
  }
  if (levels < 1) return Status::InvalidArgument("a garage needs at least one level");
  if (!(scale >= 0.0) || !std::isfinite(scale))
    return Status::InvalidArgument("simulation scale must be >= 0 metres");
  if (!(translation_sigma > 0.0) || !(rotation_sigma > 0.0) || !std::isfinite(translation_sigma) ||
      !std::isfinite(rotation_sigma)) {
    return Status::InvalidArgument("simulation noise sigmas must be positive and finite");
  }
  if (!(loop_probability >= 0.0 && loop_probability <= 1.0)) {
    return Status::InvalidArgument("loop_probability must be in [0, 1]");
  }
  if (!(outlier_ratio >= 0.0 && outlier_ratio < 1.0))
    return Status::InvalidArgument("outlier_ratio must be in [0, 1)");
  if (random_loop_closures < 0 || random_loop_closures > kMaxSimulatedPoses) {
    return Status::InvalidArgument("random_loop_closures must be in [0, " +
                                   std::to_string(kMaxSimulatedPoses) + "]");
  }
  if (random_loop_closures > 0 && pose_count < 3) {
    return Status::InvalidArgument("random_loop_closures need at least 3 poses");
  }
  return Status::Ok();
}

Status Simulate(const SimulationOptions& options, PoseGraph* graph, SimulatedGraph* truth) {
  CAIRN_RETURN_IF_ERROR(options.Validate());
  if (!graph->vertices().empty())
    return Status::FailedPrecondition("simulating into a non-empty graph");
  internal::WorldPath path;
  CAIRN_RETURN_IF_ERROR(internal::GenerateWorldPath(
      options, static_cast<uint32_t>(Engine(options.seed, kWalkStream)()), &path));
  const bool planar = IsPlanarWorld(options.world);
  const VertexKind kind = planar ? VertexKind::kSE2 : VertexKind::kSE3;
  const int64_t count = static_cast<int64_t>(path.poses.size());

  MeasurementMaker maker(options, planar);
  PoseGraph built(&graph->registry());
  SimulatedGraph simulated;
  simulated.kind = kind;
  std::vector<Factor> factors;
  SE3 estimate = path.poses[0];
  for (int64_t k = 0; k < count; ++k) {
    if (k > 0) {
      const SE3 odometry = maker.Noisy(path.poses[k - 1], path.poses[k]);
      estimate = estimate * odometry;
      factors.push_back(maker.MakeFactor(k - 1, k, odometry));
    }
    std::array<double, kMaxVertexAmbientSize> values{}, true_values{};
    if (planar) {
      ToSE2(estimate).ToArray(values.data());
      ToSE2(path.poses[k]).ToArray(true_values.data());
    } else {
      estimate.ToArray(values.data());
      path.poses[k].ToArray(true_values.data());
    }
    CAIRN_RETURN_IF_ERROR(built.AddVertex(k, kind, values.data()));
    simulated.ids.push_back(k);
    simulated.ground_truth.push_back(true_values);
  }
  simulated.odometry_factors = factors.size();

  std::mt19937 loop_engine = Engine(options.seed, kLoopStream);
  std::bernoulli_distribution keep(options.loop_probability);
  for (const auto& [earlier, later] : path.loops) {
    if (!keep(loop_engine)) continue;
    factors.push_back(
        maker.MakeFactor(earlier, later, maker.Noisy(path.poses[earlier], path.poses[later])));
  }
  if (options.random_loop_closures > 0) {
    std::mt19937 random_loops = Engine(options.seed, kRandomLoopStream);
    std::uniform_int_distribution<int64_t> pick(0, count - 1);
    for (int64_t added = 0; added < options.random_loop_closures;) {
      int64_t a = pick(random_loops), b = pick(random_loops);
      if (a > b) std::swap(a, b);
      if (b - a < 2) continue;
      factors.push_back(maker.MakeFactor(a, b, maker.Noisy(path.poses[a], path.poses[b])));
      ++added;
    }
  }
  simulated.loop_closures = factors.size() - simulated.odometry_factors;

  for (Factor& factor : factors) CAIRN_RETURN_IF_ERROR(built.AddFactor(std::move(factor)));
  OutlierOptions outliers;
  const double wanted = static_cast<double>(simulated.loop_closures) * options.outlier_ratio /
                        (1.0 - options.outlier_ratio);
  if (!(wanted <= static_cast<double>(kMaxSimulatedPoses))) {
    return Status::InvalidArgument("outlier_ratio " + FormatDouble(options.outlier_ratio) +
                                   " asks for more than " + std::to_string(kMaxSimulatedPoses) +
                                   " outliers");
  }
  outliers.count = std::llround(wanted);
  outliers.reach = 10.0 * options.ScaleOrDefault();
  outliers.seed = Engine(options.seed, kOutlierStream)();
  if (outliers.count > 0)
    CAIRN_RETURN_IF_ERROR(PlantOutlierLoopClosures(outliers, &built, &simulated.outlier_factors));
  *graph = std::move(built);
  if (truth != nullptr) *truth = std::move(simulated);
  return Status::Ok();
}

Status GroundTruthGraph(const SimulatedGraph& truth, const FactorRegistry* registry,
                        PoseGraph* out) {
  if (truth.ids.size() != truth.ground_truth.size()) {
    return Status::InvalidArgument("ground truth has " + std::to_string(truth.ids.size()) +
                                   " ids but " + std::to_string(truth.ground_truth.size()) +
                                   " poses");
  }
  PoseGraph built(registry);
  for (size_t i = 0; i < truth.ids.size(); ++i) {
    CAIRN_RETURN_IF_ERROR(built.AddVertex(truth.ids[i], truth.kind, truth.ground_truth[i].data()));
  }
  *out = std::move(built);
  return Status::Ok();
}

}  // namespace cairn
