// Writes beacon_walk.g2o to stdout, the graph the range-beacon example and its tests read:
//   make_beacon_walk > examples/range_beacon/beacon_walk.g2o
// The ground truth is a 4 m x 4 m square walked in 1 m steps, three beacons and a floor marker at
// the far corner; every measurement is the true value plus zero-mean Gaussian noise at the sigma
// its information states, drawn so that each factor's error (in its own coordinates) is exactly
// that Gaussian: odometry Z = T_true * N with N = (n_x, n_y, n_theta) (error N^-1, isotropic
// translation), ranges and the marker's position additive. The vertices are the noisy odometry
// chained from the dock (pose 0, the truth, FIX'd) and each beacon 0.75 m from its truth in a
// random direction. Deterministic: a fixed seed and portable normals (cairn/cli/portable_normal.h).
#include <cmath>
#include <cstdint>
#include <cstdio>

#include "cairn/cli/portable_normal.h"

namespace {

constexpr uint32_t kSeed = 1;
constexpr int kPoses = 16;
constexpr int kBeacons = 3;
constexpr int kMarkerPose = 8;                 // the square's far corner, (4, 4)
constexpr double kOdometryTranslation = 0.01;  // metres per axis, per 1 m step
constexpr double kOdometryHeading = 0.1;       // radians per step
constexpr double kRangeSigma = 0.01;           // metres
constexpr double kMarkerSigma = 0.01;          // metres per axis
constexpr double kBeaconGuessOffset = 0.75;    // metres
constexpr double kTrueBeacons[kBeacons][2] = {{2, -1.5}, {5.5, 2.5}, {-1, 3.5}};

struct Pose {
  double x, y, theta;
};

double Wrap(double angle) { return std::atan2(std::sin(angle), std::cos(angle)); }

// a * b.
Pose Compose(const Pose& a, const Pose& b) {
  const double c = std::cos(a.theta), s = std::sin(a.theta);
  return {a.x + c * b.x - s * b.y, a.y + s * b.x + c * b.y, Wrap(a.theta + b.theta)};
}

// Pose k of the square: 1 m steps from (0, 0) along +x, a 90 degree left turn at every corner.
Pose TruePose(int k) {
  const int side = k / 4, along = k % 4;
  const double corners[4][2] = {{0, 0}, {4, 0}, {4, 4}, {0, 4}};
  const double directions[4][2] = {{1, 0}, {0, 1}, {-1, 0}, {0, -1}};
  return {corners[side][0] + along * directions[side][0],
          corners[side][1] + along * directions[side][1], Wrap(M_PI / 2 * side)};
}

}  // namespace

int main() {
  cairn::cli::PortableNormal normal(kSeed);
  // Odometry and the chained guess.
  Pose odometry[kPoses - 1];
  Pose guess[kPoses];
  guess[0] = TruePose(0);
  for (int k = 0; k + 1 < kPoses; ++k) {
    const Pose a = TruePose(k), b = TruePose(k + 1);
    const Pose relative = {1.0, 0.0, Wrap(b.theta - a.theta)};
    const Pose noise = {kOdometryTranslation * normal(), kOdometryTranslation * normal(),
                        kOdometryHeading * normal()};
    odometry[k] = Compose(relative, noise);
    guess[k + 1] = Compose(guess[k], odometry[k]);
  }
  double ranges[kPoses][kBeacons];
  for (int k = 0; k < kPoses; ++k) {
    const Pose p = TruePose(k);
    for (int j = 0; j < kBeacons; ++j) {
      ranges[k][j] =
          std::hypot(kTrueBeacons[j][0] - p.x, kTrueBeacons[j][1] - p.y) + kRangeSigma * normal();
    }
  }
  const Pose corner = TruePose(kMarkerPose);
  const double marker[2] = {corner.x + kMarkerSigma * normal(), corner.y + kMarkerSigma * normal()};

  std::printf(
      "# A robot drives 15 steps of 1 m around a 4 m x 4 m square (a 90 degree left turn after "
      "every\n"
      "# 4th; no loop closure) from its dock (pose 0, FIX'd: the map frame) and ranges three "
      "radio\n"
      "# beacons from every pose (EDGE_SE2_RANGE, sigma 1 cm). Its wheel odometry (EDGE_SE2) "
      "measures\n"
      "# distance well (sigma 1 cm per axis) and heading poorly (0.1 rad per step: wheel slip), "
      "and\n"
      "# the vertices are that odometry chained from the dock: the square bends, and each "
      "beacon's\n"
      "# guess is 0.75 m from its true place. Ranges alone fix the poses and beacons only up to a\n"
      "# rotation about the dock; a surveyed floor marker at the far corner (EDGE_PRIOR_SE2_XY on\n"
      "# pose 8, sigma 1 cm per axis) fixes that rotation. All noise is zero-mean Gaussian at the\n"
      "# sigmas the information entries state; written by make_beacon_walk.cc (seed %u).\n"
      "# VERTEX_BEACON and EDGE_SE2_RANGE are the variable and factor types of this directory's "
      "plugin\n"
      "# (range_beacon.h). True beacons: 100 (2, -1.5), 101 (5.5, 2.5), 102 (-1, 3.5); true "
      "poses:\n"
      "# 1 m steps from (0, 0) along +x, heading 0, then pi/2, pi, -pi/2 from poses 4, 8, 12 on.\n",
      kSeed);
  for (int k = 0; k < kPoses; ++k) {
    std::printf("VERTEX_SE2 %d %g %g %g\n", k, guess[k].x, guess[k].y, guess[k].theta);
  }
  for (int j = 0; j < kBeacons; ++j) {
    const double direction = 2 * M_PI * normal.Uniform();
    std::printf("VERTEX_BEACON %d %g %g\n", 100 + j,
                kTrueBeacons[j][0] + kBeaconGuessOffset * std::cos(direction),
                kTrueBeacons[j][1] + kBeaconGuessOffset * std::sin(direction));
  }
  std::printf("FIX 0\n");
  const double translation_information = 1.0 / (kOdometryTranslation * kOdometryTranslation);
  const double heading_information = 1.0 / (kOdometryHeading * kOdometryHeading);
  for (int k = 0; k + 1 < kPoses; ++k) {
    std::printf("EDGE_SE2 %d %d %g %g %g %g 0 0 %g 0 %g\n", k, k + 1, odometry[k].x, odometry[k].y,
                odometry[k].theta, translation_information, translation_information,
                heading_information);
  }
  const double marker_information = 1.0 / (kMarkerSigma * kMarkerSigma);
  std::printf("EDGE_PRIOR_SE2_XY %d %g %g %g 0 %g\n", kMarkerPose, marker[0], marker[1],
              marker_information, marker_information);
  for (int k = 0; k < kPoses; ++k) {
    for (int j = 0; j < kBeacons; ++j) {
      std::printf("EDGE_SE2_RANGE %d %d %g %g\n", k, 100 + j, ranges[k][j],
                  1.0 / (kRangeSigma * kRangeSigma));
    }
  }
  return 0;
}
