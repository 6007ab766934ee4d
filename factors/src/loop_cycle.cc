#include "cairn/factors/loop_cycle.h"

#include <cmath>
#include <string>
#include <utility>
#include <vector>

#include <glog/logging.h>
#include <Eigen/Geometry>

#include "cairn/core/manifolds.h"
#include "cairn/core/pose.h"
#include "factor_type_util.h"

namespace cairn {
namespace {

Eigen::Matrix3d Hat(const Eigen::Vector3d& v) {
  Eigen::Matrix3d m;
  m << 0, -v.z(), v.y(), v.z(), 0, -v.x(), -v.y(), v.x(), 0;
  return m;
}

Eigen::Vector2d Rotated(const SE2& pose, const Eigen::Vector2d& v) { return pose.Rotation() * v; }
Eigen::Vector3d Rotated(const SE3& pose, const Eigen::Vector3d& v) { return pose.q * v; }

// Step i of a loop of `Pose`s: A_i = Y_i, or Y_i^-1 where the loop runs against the factor.
template <typename Pose>
Pose Step(const std::vector<bool>& forward, double const* const* blocks, int i) {
  const Pose y = Pose::FromArray(blocks[i]);
  return forward[i] ? y : y.Inverse();
}

// post[i] = the translation of Post = A_{i+1} ... A_n, for i < n (post[n - 1] = post[n] = 0).
template <typename Pose, typename Vector>
std::vector<Vector> PostTranslations(const std::vector<bool>& forward,
                                     double const* const* blocks) {
  const int n = static_cast<int>(forward.size());
  std::vector<Vector> post(n + 1, Vector::Zero());
  for (int i = n - 1; i >= 1; --i) {
    const Pose a = Step<Pose>(forward, blocks, i);
    post[i - 1] = a.t + Rotated(a, post[i]);
  }
  return post;
}

// SE2 steps A_i = Y_i^(+-1). Perturbation of Y = (t, theta): (t + dt, theta + dtheta).
//   forward:  de_t/ddt = R_pre,           de_t/ddtheta = R_pre J R_Y t_post,           de_theta =
//   +1
//   backward: de_t/ddt = -R_pre R_Y^T,    de_t/ddtheta = R_pre J R_Y^T (t_Y - t_post),  de_theta =
//   -1 with Pre = R^-1 A_1 ... A_{i-1}, Post = A_{i+1} ... A_n and J the 90-degree rotation.
void EvaluateSE2(const std::vector<bool>& forward, const double* reference,
                 double const* const* blocks, double* error, double* jacobians) {
  const int n = static_cast<int>(forward.size());
  const std::vector<Eigen::Vector2d> post =
      jacobians != nullptr ? PostTranslations<SE2, Eigen::Vector2d>(forward, blocks)
                           : std::vector<Eigen::Vector2d>();
  SE2 product = SE2::FromArray(reference).Inverse();
  Eigen::Matrix2d j90;
  j90 << 0, -1, 1, 0;
  for (int i = 0; i < n; ++i) {
    if (jacobians != nullptr) {
      Eigen::Map<Eigen::Matrix<double, 3, 3, Eigen::RowMajor>> jac(jacobians + 9 * i);
      const Eigen::Matrix2d r_pre = product.Rotation();
      const SE2 y = SE2::FromArray(blocks[i]);
      const Eigen::Matrix2d r_y = y.Rotation();
      jac.setZero();
      if (forward[i]) {
        jac.topLeftCorner<2, 2>() = r_pre;
        jac.topRightCorner<2, 1>() = r_pre * j90 * r_y * post[i];
        jac(2, 2) = 1.0;
      } else {
        jac.topLeftCorner<2, 2>() = -r_pre * r_y.transpose();
        jac.topRightCorner<2, 1>() = r_pre * j90 * r_y.transpose() * (y.t - post[i]);
        jac(2, 2) = -1.0;
      }
    }
    product = product * Step<SE2>(forward, blocks, i);
  }
  error[0] = product.t.x();
  error[1] = product.t.y();
  error[2] = WrapAngle(product.theta);
}

// SE3 steps. Perturbation of Y = (t, q) on SE3Manifold: (t + dt, [sin|dr| dr/|dr|, cos|dr|] * q),
// i.e. R_Y -> Exp(2 dr) R_Y. With E = R^-1 A_1 ... A_n, e = [t_E, s q_E.vec()] (s = sign q_E.w),
// and G = s/2 (w_E I - [v_E]x) the derivative of s q_E.vec() under E -> Exp(phi) E:
//   forward:  de_t/ddt = R_pre,  de_t/ddr = -2 R_pre [R_Y t_post]x,  de_r/ddr = 2 G R_pre
//   backward: de_t/ddt = -R_pre R_Y^T,  de_t/ddr = 2 R_pre R_Y^T [t_post - t_Y]x,
//             de_r/ddr = -2 G R_pre R_Y^T
void EvaluateSE3(const std::vector<bool>& forward, const double* reference,
                 double const* const* blocks, double* error, double* jacobians) {
  const int n = static_cast<int>(forward.size());
  const std::vector<Eigen::Vector3d> post =
      jacobians != nullptr ? PostTranslations<SE3, Eigen::Vector3d>(forward, blocks)
                           : std::vector<Eigen::Vector3d>();
  SE3 product = SE3::FromArray(reference).Inverse();
  // Rotation-part Jacobians need G of the final product: keep R_pre factors, apply G at the end.
  std::vector<Eigen::Matrix3d> rotation_factor;
  if (jacobians != nullptr) rotation_factor.resize(n);
  for (int i = 0; i < n; ++i) {
    if (jacobians != nullptr) {
      Eigen::Map<Eigen::Matrix<double, 6, 6, Eigen::RowMajor>> jac(jacobians + 36 * i);
      const Eigen::Matrix3d r_pre = product.q.toRotationMatrix();
      const SE3 y = SE3::FromArray(blocks[i]);
      const Eigen::Matrix3d r_y = y.q.toRotationMatrix();
      jac.setZero();
      if (forward[i]) {
        jac.topLeftCorner<3, 3>() = r_pre;
        jac.topRightCorner<3, 3>() = -2.0 * r_pre * Hat(r_y * post[i]);
        rotation_factor[i] = 2.0 * r_pre;
      } else {
        const Eigen::Matrix3d r_pre_yt = r_pre * r_y.transpose();
        jac.topLeftCorner<3, 3>() = -r_pre_yt;
        jac.topRightCorner<3, 3>() = 2.0 * r_pre_yt * Hat(post[i] - y.t);
        rotation_factor[i] = -2.0 * r_pre_yt;
      }
    }
    product = product * Step<SE3>(forward, blocks, i);
  }
  const double s = product.q.w() < 0.0 ? -1.0 : 1.0;
  error[0] = product.t.x();
  error[1] = product.t.y();
  error[2] = product.t.z();
  error[3] = s * product.q.x();
  error[4] = s * product.q.y();
  error[5] = s * product.q.z();
  if (jacobians != nullptr) {
    const Eigen::Matrix3d g =
        0.5 * s * (product.q.w() * Eigen::Matrix3d::Identity() - Hat(product.q.vec()));
    for (int i = 0; i < n; ++i) {
      Eigen::Map<Eigen::Matrix<double, 6, 6, Eigen::RowMajor>> jac(jacobians + 36 * i);
      jac.bottomRightCorner<3, 3>() = g * rotation_factor[i];
    }
  }
}

FactorType LoopCycleType(const char* name, const char* tag, VertexKind kind) {
  FactorType type =
      internal::FactorShape(name, tag, {VertexKindTag(kind)}, AmbientSize(kind), TangentSize(kind));
  type.make_cost = [kind](const Factor& factor) -> std::unique_ptr<ceres::CostFunction> {
    std::vector<bool> forward;
    forward.reserve(factor.vertices.size());
    for (VertexId id : factor.vertices) forward.push_back(id >= 0);
    const double* reference = static_cast<int>(factor.measurement.size()) == AmbientSize(kind)
                                  ? factor.measurement.data()
                                  : nullptr;
    return std::make_unique<LoopCycleCost>(kind, std::move(forward), reference);
  };
  type.parse = [tag](const std::vector<std::string_view>&, Factor*) {
    return Status::InvalidArgument(std::string(tag) +
                                   " is a cycle-space constraint over edges' relative poses "
                                   "(cairn/solvers/cycle_space_solver.h), not a graph-file factor");
  };
  // Never in a file (parse fails); the default layout, should one be written from code.
  type.write = [shape = type](const Factor& factor) { return WriteFactorFields(shape, factor); };
  return type;
}

}  // namespace

LoopCycleCost::LoopCycleCost(VertexKind kind, std::vector<bool> forward, const double* reference)
    : kind_(kind), forward_(std::move(forward)) {
  CHECK(!forward_.empty()) << "a loop-cycle factor needs at least one step";
  const int ambient = AmbientSize(kind), tangent = TangentSize(kind);
  reference_.assign(ambient, 0.0);
  if (kind == VertexKind::kSE3) reference_[6] = 1.0;
  if (reference != nullptr) reference_.assign(reference, reference + ambient);
  shift_ = Eigen::VectorXd::Zero(tangent);
  set_num_residuals(tangent);
  for (size_t i = 0; i < forward_.size(); ++i) mutable_parameter_block_sizes()->push_back(ambient);
}

void LoopCycleCost::SetPenalty(double scale, const Eigen::VectorXd& shift) {
  CHECK_EQ(shift.size(), TangentSize(kind_));
  scale_ = scale;
  shift_ = shift;
}

void LoopCycleCost::EvaluateTangent(double const* const* parameters, double* error,
                                    double* tangent_jacobians) const {
  if (kind_ == VertexKind::kSE2) {
    EvaluateSE2(forward_, reference_.data(), parameters, error, tangent_jacobians);
  } else {
    EvaluateSE3(forward_, reference_.data(), parameters, error, tangent_jacobians);
  }
}

bool LoopCycleCost::Evaluate(double const* const* parameters, double* residuals,
                             double** jacobians) const {
  const int n = num_steps();
  const int d = TangentSize(kind_), ambient = AmbientSize(kind_);
  Eigen::VectorXd error(d);
  std::vector<double> tangent;
  if (jacobians != nullptr) tangent.resize(static_cast<size_t>(n) * d * d);
  EvaluateTangent(parameters, error.data(), jacobians != nullptr ? tangent.data() : nullptr);
  Eigen::Map<Eigen::VectorXd>(residuals, d) = scale_ * (error + shift_);
  if (jacobians == nullptr) return true;
  // Ambient = tangent * PlusJacobian^T: the SE2 PlusJacobian is the identity, the SE3 one has
  // orthonormal columns (identity on t, Ceres' quaternion Jacobian), so its transpose is its
  // pseudo-inverse and Ceres' ambient * PlusJacobian gives back the tangent Jacobian.
  const SE3Manifold se3;
  for (int i = 0; i < n; ++i) {
    if (jacobians[i] == nullptr) continue;
    const Eigen::Map<const Eigen::MatrixXd> tangent_t(
        tangent.data() + static_cast<size_t>(d) * d * i, d, d);
    Eigen::Map<Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>> out(
        jacobians[i], d, ambient);
    // tangent_t is the transpose of the row-major block.
    if (kind_ == VertexKind::kSE2) {
      out = scale_ * tangent_t.transpose();
    } else {
      Eigen::Matrix<double, 7, 6, Eigen::RowMajor> plus;
      se3.PlusJacobian(parameters[i], plus.data());
      out = scale_ * tangent_t.transpose() * plus.transpose();
    }
  }
  return true;
}

FactorType LoopCycleSE2Type() {
  return LoopCycleType("loop_cycle_se2", kLoopCycleSE2Tag, VertexKind::kSE2);
}

FactorType LoopCycleSE3Type() {
  return LoopCycleType("loop_cycle_se3", kLoopCycleSE3Tag, VertexKind::kSE3);
}

Status RegisterLoopCycleFactors(FactorRegistry* registry) {
  CAIRN_RETURN_IF_ERROR(registry->Register(LoopCycleSE2Type()));
  return registry->Register(LoopCycleSE3Type());
}

}  // namespace cairn
