#ifndef CAIRN_TOOLKIT_TRAJECTORY_EVALUATION_H_
#define CAIRN_TOOLKIT_TRAJECTORY_EVALUATION_H_

#include <string>
#include <vector>

#include <Eigen/Core>

#include "cairn/core/pose.h"
#include "cairn/core/status.h"
#include "cairn/toolkit/trajectory.h"

namespace cairn {

// Absolute trajectory error (ATE) and relative pose error (RPE) of an estimate against a
// ground truth, as the TUM RGB-D benchmark defines them (Sturm et al., IROS 2012;
// evaluate_ate.py, evaluate_rpe.py). Inputs are associated pairs (trajectory.h). Units: metres
// for translations, radians for rotations.

enum class AlignmentType {
  kNone,  // the estimate is compared as it is
  kSE3,   // rigid: rotation and translation (TUM evaluate_ate.py)
  kSim3,  // similarity: rotation, translation and scale (monocular estimates)
};

// Parses "none", "se3", "sim3".
Status ParseAlignmentType(const std::string& name, AlignmentType* type);
const char* AlignmentTypeName(AlignmentType type);  // "none", "se3", "sim3"

// Maps estimate coordinates into the ground-truth frame: x_gt = scale * rotation * x_est +
// translation. Identity by default.
struct Alignment {
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();
  Eigen::Vector3d translation = Eigen::Vector3d::Zero();
  double scale = 1.0;

  Eigen::Vector3d Apply(const Eigen::Vector3d& point) const;
  // The pose moved into the ground-truth frame: position as a point, orientation rotated.
  SE3 Apply(const SE3& pose) const;
  // Angle of `rotation` in radians, [0, pi].
  double RotationAngle() const;
};

// The least-squares transform of the estimate positions onto the ground-truth positions
// (Umeyama 1991, Eigen::umeyama; the scale is 1 for kSE3). Fails (never returns NaN) on
// non-finite positions, fewer than 3 pairs, or a degenerate configuration: all points
// coincident or on one line, where the rotation about that line is undetermined. kNone gives
// the identity and needs no pairs.
Status AlignTrajectories(const std::vector<PosePair>& pairs, AlignmentType type,
                         Alignment* alignment);

// Summary of per-pose errors. `std` is the population standard deviation (numpy.std, as in
// the TUM scripts); `median` averages the middle two of an even count (numpy.median).
struct ErrorStatistics {
  int count = 0;
  double rmse = 0.0;
  double mean = 0.0;
  double median = 0.0;
  double std = 0.0;
  double min = 0.0;
  double max = 0.0;
};

// Fails on no errors or a non-finite one.
Status ComputeErrorStatistics(const std::vector<double>& errors, ErrorStatistics* statistics);

struct AteResult {
  Alignment alignment;
  std::vector<double> errors;  // |x_gt - alignment(x_est)| per pair, metres, pair order
  ErrorStatistics statistics;
};

// ATE: aligns (AlignTrajectories) and measures each pair's translational error.
Status ComputeAte(const std::vector<PosePair>& pairs, AlignmentType type, AteResult* result);

struct RpeResult {
  int delta = 1;
  std::vector<double> translation_errors;  // metres, one per pair index i
  std::vector<double> rotation_errors;     // radians, [0, pi]
  ErrorStatistics translation;
  ErrorStatistics rotation;
};

// RPE over a step of `delta` pairs: for pair index i (in pair order, i.e. the estimate's
// order) with i + delta in range, E_i = (Q_i^-1 Q_{i+delta})^-1 (P_i^-1 P_{i+delta}), Q ground
// truth and P the estimate moved by `alignment` (a rigid alignment leaves RPE unchanged; a
// similarity one scales the estimate's relative translations). Translation error = |trans(E)|,
// rotation error = angle of rot(E). With consecutive ids or frames, delta counts poses. Fails
// on delta < 1 or fewer than delta + 1 pairs.
Status ComputeRpe(const std::vector<PosePair>& pairs, int delta, const Alignment& alignment,
                  RpeResult* result);

}  // namespace cairn

#endif  // CAIRN_TOOLKIT_TRAJECTORY_EVALUATION_H_
