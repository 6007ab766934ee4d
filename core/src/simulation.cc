#include "cairn/core/simulation.h"

#include <cmath>
#include <map>
#include <random>
#include <utility>

#include "cairn/core/pose.h"

namespace cairn {
namespace {

Eigen::Quaterniond ExpRotation(const Eigen::Vector3d& axis_angle) {
  const double angle = axis_angle.norm();
  if (angle < 1e-12) return Eigen::Quaterniond::Identity();
  return Eigen::Quaterniond(Eigen::AngleAxisd(angle, axis_angle / angle));
}

class Noise {
 public:
  explicit Noise(uint32_t seed) : engine_(seed) {}
  double operator()(double sigma) { return sigma * normal_(engine_); }

 private:
  std::mt19937 engine_;
  std::normal_distribution<double> normal_{0.0, 1.0};
};

// Diagonal information in the SE3 error coordinates [t, q.vec()]: q.vec() ~ angle / 2.
Eigen::MatrixXd SE3Information(const SimulationOptions& options) {
  Eigen::VectorXd diagonal(6);
  const double t = 1.0 / (options.translation_sigma * options.translation_sigma);
  const double half_angle_sigma = 0.5 * options.rotation_sigma;
  const double r = 1.0 / (half_angle_sigma * half_angle_sigma);
  diagonal << t, t, t, r, r, r;
  return diagonal.asDiagonal();
}

Eigen::MatrixXd SE2Information(const SimulationOptions& options) {
  Eigen::VectorXd diagonal(3);
  const double t = 1.0 / (options.translation_sigma * options.translation_sigma);
  diagonal << t, t, 1.0 / (options.rotation_sigma * options.rotation_sigma);
  return diagonal.asDiagonal();
}

SE3 NoisySE3(const SE3& truth, const SimulationOptions& options, Noise* noise) {
  const double ts = options.translation_sigma, rs = options.rotation_sigma;
  const SE3 perturbation(Eigen::Vector3d((*noise)(ts), (*noise)(ts), (*noise)(ts)),
                         ExpRotation(Eigen::Vector3d((*noise)(rs), (*noise)(rs), (*noise)(rs))));
  return truth * perturbation;
}

SE2 NoisySE2(const SE2& truth, const SimulationOptions& options, Noise* noise) {
  const double ts = options.translation_sigma;
  return truth * SE2((*noise)(ts), (*noise)(ts), (*noise)(options.rotation_sigma));
}

Factor MakeFactor(const char* tag, VertexId a, VertexId b, std::vector<double> measurement,
                  Eigen::MatrixXd information) {
  Factor factor;
  factor.tag = tag;
  factor.vertices = {a, b};
  factor.measurement = std::move(measurement);
  factor.information = std::move(information);
  return factor;
}

}  // namespace

Status SimulationOptions::Validate() const {
  if (rings < 1 || poses_per_ring < 2) return Status::InvalidArgument("simulation needs rings >= 1, poses_per_ring >= 2");
  if (static_cast<int64_t>(rings) * poses_per_ring > kMaxSimulatedPoses) {
    return Status::InvalidArgument("simulation of more than " + std::to_string(kMaxSimulatedPoses) +
                                   " poses");
  }
  if (!(radius > 0.0)) return Status::InvalidArgument("simulation radius must be positive");
  if (!(translation_sigma > 0.0) || !(rotation_sigma > 0.0)) {
    return Status::InvalidArgument("simulation noise sigmas must be positive");
  }
  return Status::Ok();
}

Status SimulateSphere(const SimulationOptions& options, PoseGraph* graph, SimulatedGraph* truth) {
  CAIRN_RETURN_IF_ERROR(options.Validate());
  if (!graph->vertices().empty()) return Status::FailedPrecondition("simulating into a non-empty graph");
  const int n = options.poses_per_ring;
  const int count = options.rings * n;
  std::vector<SE3> poses(count);
  for (int k = 0; k < count; ++k) {
    // A spiral from the south to the north pole: one lap per ring.
    const double yaw = 2.0 * M_PI * (k % n) / n;
    const double elevation = -M_PI / 2 + M_PI * (k + 0.5 * n) / (count + n);
    const Eigen::Vector3d position = options.radius * Eigen::Vector3d(std::cos(elevation) * std::cos(yaw),
                                                                      std::cos(elevation) * std::sin(yaw),
                                                                      std::sin(elevation));
    // Heading along the ring, tilted with the surface.
    const Eigen::Quaterniond rotation(Eigen::AngleAxisd(yaw + M_PI / 2, Eigen::Vector3d::UnitZ()) *
                                      Eigen::AngleAxisd(elevation, Eigen::Vector3d::UnitX()));
    poses[k] = SE3(position, rotation);
  }
  Noise noise(options.seed);
  PoseGraph built(&graph->registry());
  SimulatedGraph simulated;
  SE3 estimate = poses[0];
  std::vector<Factor> factors;
  for (int k = 0; k < count; ++k) {
    if (k > 0) {
      const SE3 odometry = NoisySE3(poses[k - 1].Between(poses[k]), options, &noise);
      estimate = estimate * odometry;
      std::vector<double> z(7);
      odometry.ToArray(z.data());
      factors.push_back(MakeFactor("EDGE_SE3:QUAT", k - 1, k, z, SE3Information(options)));
    }
    double values[7];
    estimate.ToArray(values);
    CAIRN_RETURN_IF_ERROR(built.AddVertex(k, VertexKind::kSE3, values));
    simulated.ids.push_back(k);
    std::array<double, kMaxVertexAmbientSize> true_values{};
    poses[k].ToArray(true_values.data());
    simulated.ground_truth.push_back(true_values);
  }
  for (int k = n; k < count; ++k) {
    const SE3 loop = NoisySE3(poses[k - n].Between(poses[k]), options, &noise);
    std::vector<double> z(7);
    loop.ToArray(z.data());
    factors.push_back(MakeFactor("EDGE_SE3:QUAT", k - n, k, z, SE3Information(options)));
  }
  for (Factor& factor : factors) CAIRN_RETURN_IF_ERROR(built.AddFactor(std::move(factor)));
  *graph = std::move(built);
  if (truth != nullptr) *truth = std::move(simulated);
  return Status::Ok();
}

Status SimulateManhattan(const SimulationOptions& options, PoseGraph* graph, SimulatedGraph* truth) {
  CAIRN_RETURN_IF_ERROR(options.Validate());
  if (!graph->vertices().empty()) return Status::FailedPrecondition("simulating into a non-empty graph");
  const int count = options.rings * options.poses_per_ring;
  std::mt19937 walk(options.seed + 7919);
  Noise noise(options.seed);
  // Cells are bounded so the walk keeps revisiting them.
  const int half_extent = std::max(2, static_cast<int>(std::sqrt(count) / 3));
  std::vector<SE2> poses;
  int x = 0, y = 0, heading = 0;  // heading in quarter turns
  for (int k = 0; k < count; ++k) {
    poses.emplace_back(x * options.radius, y * options.radius, WrapAngle(heading * M_PI / 2));
    const int turn = std::uniform_int_distribution<int>(0, 5)(walk);  // mostly straight
    if (turn == 4) heading = (heading + 1) % 4;
    if (turn == 5) heading = (heading + 3) % 4;
    int nx = x + (heading == 0) - (heading == 2), ny = y + (heading == 1) - (heading == 3);
    if (std::abs(nx) > half_extent || std::abs(ny) > half_extent) {
      heading = (heading + 2) % 4;
      nx = x + (heading == 0) - (heading == 2);
      ny = y + (heading == 1) - (heading == 3);
    }
    x = nx;
    y = ny;
  }
  PoseGraph built(&graph->registry());
  SimulatedGraph simulated;
  std::vector<Factor> factors;
  std::map<std::pair<int, int>, std::vector<int>> visits;  // cell -> pose indices
  SE2 estimate = poses[0];
  for (int k = 0; k < count; ++k) {
    if (k > 0) {
      const SE2 odometry = NoisySE2(poses[k - 1].Between(poses[k]), options, &noise);
      estimate = estimate * odometry;
      factors.push_back(MakeFactor("EDGE_SE2", k - 1, k, {odometry.t.x(), odometry.t.y(), odometry.theta},
                                   SE2Information(options)));
    }
    double values[3];
    estimate.ToArray(values);
    CAIRN_RETURN_IF_ERROR(built.AddVertex(k, VertexKind::kSE2, values));
    simulated.ids.push_back(k);
    std::array<double, kMaxVertexAmbientSize> true_values{};
    poses[k].ToArray(true_values.data());
    simulated.ground_truth.push_back(true_values);
    const std::pair<int, int> cell(static_cast<int>(std::lround(poses[k].t.x() / options.radius)),
                                   static_cast<int>(std::lround(poses[k].t.y() / options.radius)));
    std::vector<int>& earlier = visits[cell];
    for (int j : earlier) {
      if (k - j > 2) {
        const SE2 loop = NoisySE2(poses[j].Between(poses[k]), options, &noise);
        factors.push_back(MakeFactor("EDGE_SE2", j, k, {loop.t.x(), loop.t.y(), loop.theta},
                                     SE2Information(options)));
        break;  // one closure per revisit
      }
    }
    earlier.push_back(k);
  }
  for (Factor& factor : factors) CAIRN_RETURN_IF_ERROR(built.AddFactor(std::move(factor)));
  *graph = std::move(built);
  if (truth != nullptr) *truth = std::move(simulated);
  return Status::Ok();
}

}  // namespace cairn
