#ifndef CAIRN_SOLVERS_SRC_CYCLE_PROBLEM_H_
#define CAIRN_SOLVERS_SRC_CYCLE_PROBLEM_H_

#include <array>
#include <memory>
#include <string>
#include <vector>

#include <ceres/cost_function.h>
#include <ceres/manifold.h>
#include <Eigen/Core>

#include "cairn/core/manifolds.h"
#include "cairn/core/pose_graph.h"
#include "cairn/core/status.h"
#include "cairn/core/vertex.h"
#include "cairn/factors/loop_cycle.h"
#include "cairn/solvers/cycle_basis.h"
#include "cairn/solvers/cycle_space_solver.h"

namespace cairn {
namespace internal {

using Ambient = std::array<double, kMaxVertexAmbientSize>;
// d x d blocks and d-vectors (d = 3 or 6) without heap allocation.
using Small = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::ColMajor, 6, 6>;
using SmallVector = Eigen::Matrix<double, Eigen::Dynamic, 1, Eigen::ColMajor, 6, 1>;
using RowBlock = Eigen::Map<Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>>;
using ConstRowBlock =
    Eigen::Map<const Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>>;

// X^-1 * Y and X * Y in the ambient layout of `kind`.
Ambient Between(VertexKind kind, const double* x, const double* y);
Ambient Compose(VertexKind kind, const double* x, const double* y, bool invert_y);

// One hard constraint: a loop (reference identity) or a path equation.
struct CycleConstraint {
  std::vector<CycleStep> steps;
  Ambient reference{};
};

// The graph's vertex kind, or a FailedPrecondition when the cycle-space solver cannot take the
// graph (see OptimizeCycleSpace).
Status CheckCycleGraph(const PoseGraph& graph, VertexKind* kind);

// The constraints of `graph`: one loop per loop of `basis`, then the path equations `given` and
// one per FIX'd vertex that is not its component's root (`*path_equations` counts both). Fails
// on a path equation that is invalid or implied by the others.
Status BuildCycleConstraints(const PoseGraph& graph, const CycleBasis& basis, VertexKind kind,
                             const std::vector<PathEquation>& given,
                             std::vector<CycleConstraint>* constraints, int* path_equations);

// The cycle-space problem: edge variables, their priors, the constraints.
class CycleProblem {
 public:
  CycleProblem(const PoseGraph& graph, VertexKind kind) : graph_(graph), kind_(kind) {
    d_ = TangentSize(kind);
    ambient_ = AmbientSize(kind);
  }

  Status Build(const std::vector<CycleConstraint>& constraints, CycleSolverOptions::Start start);

  double* Y(int k) { return values_.data() + static_cast<size_t>(k) * ambient_; }
  std::vector<double>& values() { return values_; }
  int edges() const { return static_cast<int>(priors_.size()); }
  int constraints() const { return static_cast<int>(cycles_.size()); }
  int d() const { return d_; }
  VertexKind kind() const { return kind_; }
  const std::vector<CycleStep>& steps(int l) const { return steps_[l]; }
  ceres::CostFunction* prior(int k) { return priors_[k].get(); }
  LoopCycleCost* cycle(int l) { return cycles_[l].get(); }
  const double* identity() const { return identity_.data(); }

  // Prior residual r_k and its tangent Jacobian J_k (d x d, column-major) at Y_k.
  bool EvaluatePrior(int k, double* residual, double* tangent_jacobian);

  // Constraint l's error and (if non-null) tangent Jacobians, one row-major d x d block per step.
  void EvaluateConstraint(int l, double* error, double* jacobians);

  // Every constraint's error, stacked (constraints() * d); false if one is not finite.
  bool ConstraintErrors(Eigen::VectorXd* errors);

  double MaxConstraintError();

  double EdgeChi2();

  void Plus(int k, const double* delta);

  ceres::Manifold* manifold() {
    return kind_ == VertexKind::kSE2 ? static_cast<ceres::Manifold*>(&se2_)
                                     : static_cast<ceres::Manifold*>(&se3_);
  }

 private:
  const PoseGraph& graph_;
  VertexKind kind_;
  int d_ = 3, ambient_ = 3;
  std::vector<double> values_;
  std::vector<double> identity_;
  std::vector<std::unique_ptr<ceres::CostFunction>> priors_;
  std::vector<std::unique_ptr<LoopCycleCost>> cycles_;
  std::vector<std::vector<CycleStep>> steps_;
  SE2Manifold se2_;
  SE3Manifold se3_;
};

// Writes into `graph` the absolute poses composed along the forest of `basis` from the solved
// edge variables; fails, writing nothing, if one is not finite (`termination`, the solve's end,
// goes into that message).
Status WriteRecoveredPoses(const CycleBasis& basis, VertexKind kind, const std::string& termination,
                           CycleProblem* problem, PoseGraph* graph);

}  // namespace internal
}  // namespace cairn

#endif  // CAIRN_SOLVERS_SRC_CYCLE_PROBLEM_H_
