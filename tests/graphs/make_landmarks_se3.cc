// Writes landmarks_se3.g2o to stdout, the 3D landmark graph of tests/factors/landmark_test.cc:
//   make_landmarks_se3 > tests/graphs/landmarks_se3.g2o
// Ground truth: 8 poses on a 3 m ring, pose k at angle a = k pi/4, position
// (3 cos a, 3 sin a, 0.3 sin 2a), facing along the ring (yaw a + pi/2) and pitched nose-up by
// 0.1 cos 2a (R = Rz(a + pi/2) Ry(-0.1 cos 2a)); 5 point landmarks; every pose observes every
// landmark within 5.5 m of it. Every measurement is the truth plus zero-mean Gaussian noise with
// exactly the covariance its information states, in the factor's error coordinates (g2o's):
// odometry Z = T_true * N, N = (n_t, q(n_v)) with q(n_v) the unit quaternion of vector part n_v
// (error N^-1: -R_N^T n_t, -n_v); observations z = R^T (p - t) + n. The vertices are the odometry
// chained from pose 0 (the truth, FIX'd) and each landmark 0.2-0.4 m (uniform, random direction)
// off where its first observation (lowest pose id) puts it. Deterministic: a fixed seed and
// portable normals (cairn/cli/portable_normal.h).
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <vector>

#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <Eigen/Geometry>

#include "cairn/cli/portable_normal.h"

namespace {

constexpr uint32_t kSeed = 1;
constexpr int kPoses = 8;
constexpr double kSensingRange = 5.5;              // metres
constexpr double kTranslationInformation = 10000;  // odometry, per axis (sigma 0.01 m)
// Odometry, per quaternion vector axis: sigma 0.0032 (a rotation of 0.0063 rad per axis).
constexpr double kRotationInformation = 100000;
// Observation information, upper triangle (xx xy xz yy yz zz): sigmas 0.9-1.2 cm, correlated.
constexpr double kObservationInformation[6] = {10000, 1000, 0, 7500, -750, 12500};

struct Landmark {
  int id;
  Eigen::Vector3d position;
};
const Landmark kLandmarks[] = {{50, {0, 0, 1}},
                               {51, {4.5, 0, 0.5}},
                               {52, {0, 4.5, -0.5}},
                               {53, {-4.5, 0, 0.5}},
                               {54, {0, -4.5, 1.5}}};

Eigen::Isometry3d TruePose(int k) {
  const double a = k * M_PI / 4;
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.translation() = Eigen::Vector3d(3 * std::cos(a), 3 * std::sin(a), 0.3 * std::sin(2 * a));
  pose.linear() = (Eigen::AngleAxisd(a + M_PI / 2, Eigen::Vector3d::UnitZ()) *
                   Eigen::AngleAxisd(-0.1 * std::cos(2 * a), Eigen::Vector3d::UnitY()))
                      .toRotationMatrix();
  return pose;
}

// Three standard normals, drawn x, y, z.
Eigen::Vector3d Normal3(cairn::cli::PortableNormal* normal) {
  const double x = (*normal)(), y = (*normal)(), z = (*normal)();
  return {x, y, z};
}

// "x y z qx qy qz qw", the quaternion unit and with qw >= 0.
void PrintPose(const Eigen::Isometry3d& pose) {
  Eigen::Quaterniond q(pose.linear());
  q.normalize();
  if (q.w() < 0) q.coeffs() = -q.coeffs();
  const Eigen::Vector3d& t = pose.translation();
  std::printf("%g %g %g %g %g %g %g", t.x(), t.y(), t.z(), q.x(), q.y(), q.z(), q.w());
}

}  // namespace

int main() {
  cairn::cli::PortableNormal normal(kSeed);
  // Odometry around the ring, the last factor (7 -> 0) closing the loop.
  std::vector<Eigen::Isometry3d> odometry(kPoses);
  for (int k = 0; k < kPoses; ++k) {
    const Eigen::Vector3d translation_noise = Normal3(&normal) / std::sqrt(kTranslationInformation);
    const Eigen::Vector3d vector_noise = Normal3(&normal) / std::sqrt(kRotationInformation);
    Eigen::Isometry3d noise = Eigen::Isometry3d::Identity();
    noise.translation() = translation_noise;
    noise.linear() = Eigen::Quaterniond(std::sqrt(1.0 - vector_noise.squaredNorm()),
                                        vector_noise.x(), vector_noise.y(), vector_noise.z())
                         .toRotationMatrix();
    odometry[k] = TruePose(k).inverse() * TruePose((k + 1) % kPoses) * noise;
  }
  std::vector<Eigen::Isometry3d> guess(kPoses);
  guess[0] = TruePose(0);
  for (int k = 0; k + 1 < kPoses; ++k) guess[k + 1] = guess[k] * odometry[k];

  Eigen::Matrix3d information;
  information << kObservationInformation[0], kObservationInformation[1], kObservationInformation[2],
      kObservationInformation[1], kObservationInformation[3], kObservationInformation[4],
      kObservationInformation[2], kObservationInformation[4], kObservationInformation[5];
  const Eigen::Matrix3d noise_factor = information.inverse().llt().matrixL();  // covariance = L L^T
  struct Observation {
    int pose, landmark;
    Eigen::Vector3d z;
  };
  std::vector<Observation> observations;
  for (int k = 0; k < kPoses; ++k) {
    for (int l = 0; l < 5; ++l) {
      const Eigen::Isometry3d pose = TruePose(k);
      if ((kLandmarks[l].position - pose.translation()).norm() > kSensingRange) continue;
      observations.push_back(
          {k, l, pose.inverse() * kLandmarks[l].position + noise_factor * Normal3(&normal)});
    }
  }
  Eigen::Vector3d landmark_guess[5];
  for (int l = 0; l < 5; ++l) {
    for (const Observation& observation : observations) {
      if (observation.landmark != l) continue;
      const double distance = 0.2 + 0.2 * normal.Uniform();
      landmark_guess[l] =
          guess[observation.pose] * observation.z + distance * Normal3(&normal).normalized();
      break;
    }
  }

  std::printf(
      "# 3D landmark graph for cairn's tests: 8 poses on a 3 m ring (rising and falling 0.3 m, "
      "pitch\n"
      "# +-0.1 rad), the loop closed, 5 point landmarks each seen from every pose within 5.5 m of "
      "it\n"
      "# (26 observations). Odometry sigma 1 cm / 0.0032 (quaternion vector part), landmark sigma\n"
      "# ~1 cm (correlated information), all zero-mean Gaussian. Vertices: noisy odometry chained\n"
      "# from pose 0 (FIX'd at the truth) and landmarks 0.2-0.4 m off their first observation. "
      "Offset 0\n"
      "# is the identity, as g2o needs it for EDGE_SE3_TRACKXYZ. Written by make_landmarks_se3.cc\n"
      "# (seed %u), which states the true poses. Truth: landmark 50 (0, 0, 1), 51 (4.5, 0, 0.5),\n"
      "# 52 (0, 4.5, -0.5), 53 (-4.5, 0, 0.5), 54 (0, -4.5, 1.5).\n",
      kSeed);
  std::printf("PARAMS_SE3OFFSET 0 0 0 0 0 0 0 1\n");
  for (int k = 0; k < kPoses; ++k) {
    std::printf("VERTEX_SE3:QUAT %d ", k);
    PrintPose(guess[k]);
    std::printf("\n");
  }
  for (int l = 0; l < 5; ++l) {
    std::printf("VERTEX_TRACKXYZ %d %g %g %g\n", kLandmarks[l].id, landmark_guess[l].x(),
                landmark_guess[l].y(), landmark_guess[l].z());
  }
  std::printf("FIX 0\n");
  for (int k = 0; k < kPoses; ++k) {
    std::printf("EDGE_SE3:QUAT %d %d ", k, (k + 1) % kPoses);
    PrintPose(odometry[k]);
    const double t = kTranslationInformation, r = kRotationInformation;
    std::printf(" %g 0 0 0 0 0 %g 0 0 0 0 %g 0 0 0 %g 0 0 %g 0 %g\n", t, t, t, r, r, r);
  }
  for (const Observation& observation : observations) {
    std::printf("EDGE_SE3_TRACKXYZ %d %d 0 %g %g %g", observation.pose,
                kLandmarks[observation.landmark].id, observation.z.x(), observation.z.y(),
                observation.z.z());
    for (const double entry : kObservationInformation) std::printf(" %g", entry);
    std::printf("\n");
  }
  return 0;
}
