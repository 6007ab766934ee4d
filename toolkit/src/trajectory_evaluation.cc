#include "cairn/toolkit/trajectory_evaluation.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <string>

#include <Eigen/Geometry>
#include <Eigen/SVD>

#include "cairn/core/enum_names.h"

namespace cairn {
namespace {

// The second singular value of the cross-covariance below this fraction of the first means
// the points lie on a line (exactly collinear points give ~1e-16 from rounding).
constexpr double kCollinearRatio = 1e-10;
// Points whose spread is below this fraction of their magnitude coincide (to rounding).
constexpr double kCoincidentRatio = 1e-12;

// Angle of a rotation in radians, [0, pi]: 2 atan2(|v|, |w|). The same number as TUM's
// arccos((trace(R) - 1) / 2) clamped to [-1, 1], without arccos' loss of precision near 0.
double RotationAngle(const Eigen::Quaterniond& q) {
  return 2.0 * std::atan2(q.vec().norm(), std::abs(q.w()));
}

// Whether the columns of `points` (3 x n) all coincide to rounding.
bool Coincident(const Eigen::Matrix3Xd& points) {
  const Eigen::Vector3d mean = points.rowwise().mean();
  const double spread = (points.colwise() - mean).colwise().norm().maxCoeff();
  const double magnitude = points.colwise().norm().maxCoeff();
  return !(spread > kCoincidentRatio * std::max(magnitude, 1.0));
}

}  // namespace

constexpr internal::EnumName<AlignmentType> kAlignmentTypeNames[] = {
    {AlignmentType::kNone, "none"}, {AlignmentType::kSE3, "se3"}, {AlignmentType::kSim3, "sim3"}};

CAIRN_ENUM_NAME_FUNCTIONS(AlignmentType, kAlignmentTypeNames, "alignment", ParseAlignmentType,
                          AlignmentTypeName)

Eigen::Vector3d Alignment::Apply(const Eigen::Vector3d& point) const {
  return scale * (rotation * point) + translation;
}

SE3 Alignment::Apply(const SE3& pose) const {
  Eigen::Quaterniond q = Eigen::Quaterniond(rotation) * pose.q;
  // Renormalized only when off by more than rounding (PoseGraph's rule), so the identity
  // alignment leaves a pose's bits alone and an aligned TUM file rewrites unchanged.
  if (std::abs(q.norm() - 1.0) > 4 * std::numeric_limits<double>::epsilon()) q.normalize();
  return SE3(Apply(pose.t), q);
}

double Alignment::RotationAngle() const {
  return cairn::RotationAngle(Eigen::Quaterniond(rotation));
}

Status AlignTrajectories(const std::vector<PosePair>& pairs, AlignmentType type,
                         Alignment* alignment) {
  if (type == AlignmentType::kNone) {
    *alignment = Alignment();
    return Status::Ok();
  }
  const int n = static_cast<int>(pairs.size());
  if (n < 3) {
    return Status::InvalidArgument(std::string(AlignmentTypeName(type)) +
                                   " alignment needs at least 3 matched poses, got " +
                                   std::to_string(n));
  }
  Eigen::Matrix3Xd estimate(3, n), groundtruth(3, n);
  for (int k = 0; k < n; ++k) {
    estimate.col(k) = pairs[k].estimate.pose.t;
    groundtruth.col(k) = pairs[k].groundtruth.pose.t;
  }
  if (!estimate.allFinite() || !groundtruth.allFinite()) {
    return Status::InvalidArgument("alignment: a matched position is not finite");
  }
  if (Coincident(estimate) || Coincident(groundtruth)) {
    return Status::InvalidArgument(
        "alignment is degenerate: the matched positions of the estimate or the ground truth "
        "all coincide");
  }
  // Umeyama's solution is unique iff the cross-covariance has rank >= 2 (not collinear).
  const Eigen::Matrix3Xd centered_estimate = estimate.colwise() - estimate.rowwise().mean();
  const Eigen::Matrix3Xd centered_groundtruth =
      groundtruth.colwise() - groundtruth.rowwise().mean();
  const Eigen::Matrix3d covariance = centered_groundtruth * centered_estimate.transpose() / n;
  const Eigen::Vector3d singular = Eigen::JacobiSVD<Eigen::Matrix3d>(covariance).singularValues();
  if (!(singular[1] > kCollinearRatio * singular[0])) {
    return Status::InvalidArgument(
        "alignment is degenerate: the " + std::to_string(n) +
        " matched positions are collinear, so the rotation about their line is undetermined");
  }
  const Eigen::Matrix4d transform =
      Eigen::umeyama(estimate, groundtruth, /*with_scaling=*/type == AlignmentType::kSim3);
  const Eigen::Matrix3d scaled_rotation = transform.topLeftCorner<3, 3>();
  // det(c R) = c^3 for a rotation R; c is exactly 1 without scaling.
  const double scale =
      type == AlignmentType::kSim3 ? std::cbrt(scaled_rotation.determinant()) : 1.0;
  Alignment result;
  result.scale = scale;
  result.rotation = scaled_rotation / scale;
  result.translation = transform.topRightCorner<3, 1>();
  if (!(scale > 0.0) || !result.rotation.allFinite() || !result.translation.allFinite() ||
      !std::isfinite(result.scale)) {
    return Status::Internal("alignment: Umeyama's solution is not finite");
  }
  *alignment = result;
  return Status::Ok();
}

Status ComputeErrorStatistics(const std::vector<double>& errors, ErrorStatistics* statistics) {
  if (errors.empty()) return Status::InvalidArgument("no errors to summarize");
  for (double error : errors) {
    if (!std::isfinite(error)) return Status::InvalidArgument("an error is not finite");
  }
  std::vector<double> sorted = errors;
  std::sort(sorted.begin(), sorted.end());
  const size_t n = sorted.size();
  double sum = 0.0, sum_of_squares = 0.0;
  for (double error : sorted) {
    sum += error;
    sum_of_squares += error * error;
  }
  ErrorStatistics result;
  result.count = static_cast<int>(n);
  result.mean = sum / n;
  result.rmse = std::sqrt(sum_of_squares / n);
  double variance = 0.0;  // two-pass, as numpy.std
  for (double error : sorted) variance += (error - result.mean) * (error - result.mean);
  result.std = std::sqrt(variance / n);
  result.median = n % 2 == 1 ? sorted[n / 2] : 0.5 * (sorted[n / 2 - 1] + sorted[n / 2]);
  result.min = sorted.front();
  result.max = sorted.back();
  *statistics = result;
  return Status::Ok();
}

Status ComputeAte(const std::vector<PosePair>& pairs, AlignmentType type, AteResult* result) {
  if (pairs.empty()) return Status::InvalidArgument("ATE: no matched poses");
  AteResult ate;
  CAIRN_RETURN_IF_ERROR(AlignTrajectories(pairs, type, &ate.alignment));
  for (const PosePair& pair : pairs) {
    ate.errors.push_back(
        (pair.groundtruth.pose.t - ate.alignment.Apply(pair.estimate.pose.t)).norm());
  }
  CAIRN_RETURN_IF_ERROR(ComputeErrorStatistics(ate.errors, &ate.statistics).WithPrefix("ATE"));
  *result = std::move(ate);
  return Status::Ok();
}

Status ComputeRpe(const std::vector<PosePair>& pairs, int delta, const Alignment& alignment,
                  RpeResult* result) {
  if (delta < 1) {
    return Status::InvalidArgument("RPE: delta must be >= 1, got " + std::to_string(delta));
  }
  if (pairs.size() < static_cast<size_t>(delta) + 1) {
    return Status::InvalidArgument("RPE with delta " + std::to_string(delta) + " needs at least " +
                                   std::to_string(int64_t{delta} + 1) + " matched poses, got " +
                                   std::to_string(pairs.size()));
  }
  RpeResult rpe;
  rpe.delta = delta;
  for (size_t i = 0; i + delta < pairs.size(); ++i) {
    const SE3 groundtruth_step =
        pairs[i].groundtruth.pose.Between(pairs[i + delta].groundtruth.pose);
    const SE3 estimate_step = alignment.Apply(pairs[i].estimate.pose)
                                  .Between(alignment.Apply(pairs[i + delta].estimate.pose));
    const SE3 error = groundtruth_step.Inverse() * estimate_step;
    rpe.translation_errors.push_back(error.t.norm());
    rpe.rotation_errors.push_back(RotationAngle(error.q));
  }
  CAIRN_RETURN_IF_ERROR(ComputeErrorStatistics(rpe.translation_errors, &rpe.translation)
                            .WithPrefix("RPE translation"));
  CAIRN_RETURN_IF_ERROR(
      ComputeErrorStatistics(rpe.rotation_errors, &rpe.rotation).WithPrefix("RPE rotation"));
  *result = std::move(rpe);
  return Status::Ok();
}

}  // namespace cairn
