#include "benchmarks/ceres_baseline.h"

#include <cmath>
#include <map>
#include <memory>
#include <vector>

#include <ceres/autodiff_cost_function.h>
#include <ceres/autodiff_manifold.h>
#include <ceres/manifold.h>
#include <ceres/problem.h>
#include <ceres/solver.h>
#include <Eigen/Cholesky>

namespace cairn {
namespace internal {
namespace {

constexpr char kSE2Tag[] = "EDGE_SE2";       // measurement [dx dy dtheta], 3x3 information
constexpr char kSE3Tag[] = "EDGE_SE3:QUAT";  // measurement [x y z qx qy qz qw], 6x6 information

// Residual weights. Ceres' pose_graph_2d/3d examples weight with information.llt().matrixL(),
// a known upstream bug: |L e|^2 = e^T L^T L e, while information = L L^T, so the cost equals
// e^T * information * e only for diagonal information. The right weight is U = L^T, the UPPER
// Cholesky factor (information = U^T U), as g2o and cairn use.
template <int kSize>
Eigen::Matrix<double, kSize, kSize> UpperSqrt(
    const Eigen::Matrix<double, kSize, kSize>& information) {
  return information.llt().matrixU();
}

// To [-pi, pi), as pose_graph_2d's NormalizeAngle; the derivative is 1 (the shift is
// piecewise constant).
template <typename T>
T NormalizeAngle(const T& radians) {
  using std::floor;
  const T two_pi(2.0 * M_PI);
  return radians - two_pi * floor((radians + T(M_PI)) / two_pi);
}

// pose_graph_2d's AngleManifold: yaw + delta wrapped. Minus is the wrapped difference (the
// example's NormalizeAngle(y) - NormalizeAngle(x) is not, across the cut).
class AngleManifold {
 public:
  template <typename T>
  bool Plus(const T* x_radians, const T* delta_radians, T* x_plus_delta_radians) const {
    *x_plus_delta_radians = NormalizeAngle(*x_radians + *delta_radians);
    return true;
  }
  template <typename T>
  bool Minus(const T* y_radians, const T* x_radians, T* y_minus_x_radians) const {
    *y_minus_x_radians = NormalizeAngle(*y_radians - *x_radians);
    return true;
  }
};

// Blocks x_a, y_a, yaw_a, x_b, y_b, yaw_b (one scalar each, as pose_graph_2d).
// g2o's EDGE_SE2 error: e = [t, wrap(theta)] of Z^-1 * (Xa^-1 * Xb). Unlike pose_graph_2d, the
// translation error is rotated into Z's frame: t = R(z)^T (R(yaw_a)^T (p_b - p_a) - t_z).
class PoseGraph2dErrorTerm {
 public:
  PoseGraph2dErrorTerm(const Eigen::Vector3d& measurement, const Eigen::Matrix3d& sqrt_information)
      : t_ab_(measurement.head<2>()), yaw_ab_(measurement[2]), sqrt_information_(sqrt_information) {
    const double c = std::cos(yaw_ab_), s = std::sin(yaw_ab_);
    inverse_rotation_ab_ << c, s, -s, c;
  }

  template <typename T>
  bool operator()(const T* x_a, const T* y_a, const T* yaw_a, const T* x_b, const T* y_b,
                  const T* yaw_b, T* residuals_ptr) const {
    using std::cos;
    using std::sin;
    const Eigen::Matrix<T, 2, 1> delta(*x_b - *x_a, *y_b - *y_a);
    const T c = cos(*yaw_a), s = sin(*yaw_a);
    Eigen::Matrix<T, 2, 1> t_ab_estimated;  // R(yaw_a)^T (p_b - p_a)
    t_ab_estimated << c * delta[0] + s * delta[1], -s * delta[0] + c * delta[1];
    Eigen::Map<Eigen::Matrix<T, 3, 1>> residuals(residuals_ptr);
    residuals.template head<2>() =
        inverse_rotation_ab_.cast<T>() * (t_ab_estimated - t_ab_.cast<T>());
    residuals(2) = NormalizeAngle((*yaw_b - *yaw_a) - T(yaw_ab_));
    residuals.applyOnTheLeft(sqrt_information_.template cast<T>());
    return true;
  }

  static ceres::CostFunction* Create(const Eigen::Vector3d& measurement,
                                     const Eigen::Matrix3d& information) {
    return new ceres::AutoDiffCostFunction<PoseGraph2dErrorTerm, 3, 1, 1, 1, 1, 1, 1>(
        new PoseGraph2dErrorTerm(measurement, UpperSqrt<3>(information)));
  }

 private:
  Eigen::Vector2d t_ab_;
  double yaw_ab_;
  Eigen::Matrix2d inverse_rotation_ab_;  // R(yaw_ab)^T
  Eigen::Matrix3d sqrt_information_;
};

// Blocks p_a, q_a, p_b, q_b (Eigen::Quaterniond memory order x y z w), as pose_graph_3d.
// g2o's EDGE_SE3:QUAT error: D = Z^-1 * (Xa^-1 * Xb), e = [D.t, D.q.vec()] with D.q's sign
// chosen so that w >= 0 (pose_graph_3d uses 2 * (q_z * q_ab^-1).vec() on the untransformed
// translation difference instead, which has the same zero but not the same cost).
class PoseGraph3dErrorTerm {
 public:
  PoseGraph3dErrorTerm(const Eigen::Vector3d& t_ab, const Eigen::Quaterniond& q_ab,
                       const Eigen::Matrix<double, 6, 6>& sqrt_information)
      : t_ab_(t_ab), inverse_q_ab_(q_ab.conjugate()), sqrt_information_(sqrt_information) {}

  template <typename T>
  bool operator()(const T* p_a_ptr, const T* q_a_ptr, const T* p_b_ptr, const T* q_b_ptr,
                  T* residuals_ptr) const {
    const Eigen::Map<const Eigen::Matrix<T, 3, 1>> p_a(p_a_ptr), p_b(p_b_ptr);
    const Eigen::Map<const Eigen::Quaternion<T>> q_a(q_a_ptr), q_b(q_b_ptr);
    // Xa^-1 * Xb
    const Eigen::Quaternion<T> q_a_inverse = q_a.conjugate();
    const Eigen::Quaternion<T> q_ab_estimated = q_a_inverse * q_b;
    const Eigen::Matrix<T, 3, 1> p_ab_estimated = q_a_inverse * (p_b - p_a);
    // Z^-1 * (Xa^-1 * Xb)
    const Eigen::Quaternion<T> inverse_q_ab = inverse_q_ab_.template cast<T>();
    const Eigen::Quaternion<T> delta_q = inverse_q_ab * q_ab_estimated;
    Eigen::Map<Eigen::Matrix<T, 6, 1>> residuals(residuals_ptr);
    residuals.template head<3>() = inverse_q_ab * (p_ab_estimated - t_ab_.template cast<T>());
    residuals.template tail<3>() = delta_q.w() < T(0) ? (-delta_q.vec()).eval() : delta_q.vec();
    residuals.applyOnTheLeft(sqrt_information_.template cast<T>());
    return true;
  }

  static ceres::CostFunction* Create(const Eigen::Vector3d& t_ab, const Eigen::Quaterniond& q_ab,
                                     const Eigen::Matrix<double, 6, 6>& information) {
    return new ceres::AutoDiffCostFunction<PoseGraph3dErrorTerm, 6, 3, 4, 3, 4>(
        new PoseGraph3dErrorTerm(t_ab, q_ab.normalized(), UpperSqrt<6>(information)));
  }

  EIGEN_MAKE_ALIGNED_OPERATOR_NEW

 private:
  Eigen::Vector3d t_ab_;
  Eigen::Quaterniond inverse_q_ab_;
  Eigen::Matrix<double, 6, 6> sqrt_information_;
};

// The baseline's own copies of the poses; std::map keeps the block addresses stable.
struct Pose2d {
  double x = 0.0;
  double y = 0.0;
  double yaw_radians = 0.0;
};

struct Pose3d {
  Eigen::Vector3d p = Eigen::Vector3d::Zero();
  Eigen::Quaterniond q = Eigen::Quaterniond::Identity();
  EIGEN_MAKE_ALIGNED_OPERATOR_NEW
};

using Poses2d = std::map<VertexId, Pose2d>;
using Poses3d = std::map<VertexId, Pose3d, std::less<VertexId>,
                         Eigen::aligned_allocator<std::pair<const VertexId, Pose3d>>>;

class BaselineProblem {
 public:
  BaselineProblem() {
    ceres::Problem::Options options;
    options.manifold_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;  // owned below
    problem_ = std::make_unique<ceres::Problem>(options);
  }

  // Every factor must be EDGE_SE2 or EDGE_SE3:QUAT; checked before anything reaches Ceres.
  Status Build(const PoseGraph& graph) {
    for (const Factor& factor : graph.factors()) {
      if (factor.tag != kSE2Tag && factor.tag != kSE3Tag) {
        return Status::InvalidArgument("Ceres baseline: unsupported factor tag " + factor.tag +
                                       " (EDGE_SE2, EDGE_SE3:QUAT only)");
      }
    }
    for (const Factor& factor : graph.factors()) {
      const Vertex& a = *graph.FindVertex(factor.vertices[0]);
      const Vertex& b = *graph.FindVertex(factor.vertices[1]);
      if (factor.tag == kSE2Tag) {
        Pose2d* pose_a = AddPose2d(a);
        Pose2d* pose_b = AddPose2d(b);
        problem_->AddResidualBlock(
            PoseGraph2dErrorTerm::Create(Eigen::Vector3d(factor.measurement.data()),
                                         factor.information),
            nullptr, &pose_a->x, &pose_a->y, &pose_a->yaw_radians, &pose_b->x, &pose_b->y,
            &pose_b->yaw_radians);
      } else {
        const double* m = factor.measurement.data();
        Pose3d* pose_a = AddPose3d(a);
        Pose3d* pose_b = AddPose3d(b);
        problem_->AddResidualBlock(
            PoseGraph3dErrorTerm::Create(
                Eigen::Vector3d(m), Eigen::Quaterniond(m[6], m[3], m[4], m[5]), factor.information),
            nullptr, pose_a->p.data(), pose_a->q.coeffs().data(), pose_b->p.data(),
            pose_b->q.coeffs().data());
      }
    }
    FixGauge(graph);
    return Status::Ok();
  }

  ceres::Problem* problem() { return problem_.get(); }

 private:
  Pose2d* AddPose2d(const Vertex& vertex) {
    auto [it, inserted] = poses_2d_.try_emplace(vertex.id);
    if (inserted) {
      it->second = Pose2d{vertex.estimate[0], vertex.estimate[1], vertex.estimate[2]};
      problem_->AddParameterBlock(&it->second.yaw_radians, 1, &angle_manifold_);
    }
    return &it->second;
  }

  Pose3d* AddPose3d(const Vertex& vertex) {
    auto [it, inserted] = poses_3d_.try_emplace(vertex.id);
    if (inserted) {
      const double* e = vertex.estimate.data();
      it->second.p = Eigen::Vector3d(e);
      it->second.q = Eigen::Quaterniond(e[6], e[3], e[4], e[5]).normalized();
      problem_->AddParameterBlock(it->second.q.coeffs().data(), 4, &quaternion_manifold_);
    }
    return &it->second;
  }

  // pose_graph_2d/3d hold the first pose constant; per connected component here, and a
  // component's FIX'd vertices instead when it has any (cairn's gauge rule, solvers/gauge.h,
  // without its priors: the yardstick has none).
  void FixGauge(const PoseGraph& graph) {
    const std::vector<Vertex>& vertices = graph.vertices();
    for (const std::vector<int>& component : graph.ConnectedComponents()) {
      std::vector<VertexId> constant;
      for (int index : component) {
        if (vertices[index].fixed) constant.push_back(vertices[index].id);
      }
      if (constant.empty()) constant.push_back(vertices[component.front()].id);  // lowest id
      for (VertexId id : constant) SetConstant(id);
    }
  }

  // No-op for a vertex without factors (not in the problem).
  void SetConstant(VertexId id) {
    if (auto it = poses_2d_.find(id); it != poses_2d_.end()) {
      problem_->SetParameterBlockConstant(&it->second.x);
      problem_->SetParameterBlockConstant(&it->second.y);
      problem_->SetParameterBlockConstant(&it->second.yaw_radians);
    }
    if (auto it = poses_3d_.find(id); it != poses_3d_.end()) {
      problem_->SetParameterBlockConstant(it->second.p.data());
      problem_->SetParameterBlockConstant(it->second.q.coeffs().data());
    }
  }

  ceres::AutoDiffManifold<AngleManifold, 1, 1> angle_manifold_;
  ceres::EigenQuaternionManifold quaternion_manifold_;
  Poses2d poses_2d_;
  Poses3d poses_3d_;
  std::unique_ptr<ceres::Problem> problem_;  // declared last: destroyed before the blocks
};

}  // namespace

Status SolveCeresBaseline(const PoseGraph& graph, const CeresBaselineOptions& options,
                          CeresBaselineSummary* summary) {
  if (graph.factors().empty()) {
    return Status::FailedPrecondition("the graph has no factors to optimize");
  }
  BaselineProblem problem;
  CAIRN_RETURN_IF_ERROR(problem.Build(graph));

  ceres::Solver::Options solver_options;  // trust_region_strategy_type: LEVENBERG_MARQUARDT
  solver_options.max_num_iterations = options.max_num_iterations;
  solver_options.linear_solver_type = ceres::SPARSE_NORMAL_CHOLESKY;
  solver_options.num_threads = options.num_threads;
  std::string why;
  if (!solver_options.IsValid(&why)) {
    return Status::InvalidArgument("Ceres baseline options: " + why);
  }
  ceres::Solver::Summary ceres_summary;
  ceres::Solve(solver_options, problem.problem(), &ceres_summary);

  *summary = CeresBaselineSummary();
  summary->initial_chi2 = 2.0 * ceres_summary.initial_cost;
  summary->final_chi2 = 2.0 * ceres_summary.final_cost;
  summary->iterations = static_cast<int>(ceres_summary.iterations.size()) - 1;
  summary->solve_seconds = ceres_summary.total_time_in_seconds;
  summary->termination = ceres::TerminationTypeToString(ceres_summary.termination_type);
  for (const ceres::IterationSummary& iteration : ceres_summary.iterations) {
    summary->trace.push_back({iteration.iteration, 2.0 * iteration.cost,
                              iteration.cumulative_time_in_seconds, iteration.step_is_successful});
  }
  if (ceres_summary.termination_type == ceres::FAILURE) {
    return Status::Internal("Ceres baseline failed: " + ceres_summary.message);
  }
  return Status::Ok();
}

std::unique_ptr<ceres::CostFunction> MakeBaselineSE2Cost(const Eigen::Vector3d& measurement,
                                                         const Eigen::Matrix3d& information) {
  return std::unique_ptr<ceres::CostFunction>(
      PoseGraph2dErrorTerm::Create(measurement, information));
}

std::unique_ptr<ceres::CostFunction> MakeBaselineSE3Cost(
    const Eigen::Vector3d& t, const Eigen::Quaterniond& q,
    const Eigen::Matrix<double, 6, 6>& information) {
  return std::unique_ptr<ceres::CostFunction>(PoseGraph3dErrorTerm::Create(t, q, information));
}

}  // namespace internal
}  // namespace cairn
