#ifndef CAIRN_FACTORS_LOOP_CYCLE_H_
#define CAIRN_FACTORS_LOOP_CYCLE_H_

#include <vector>

#include <ceres/cost_function.h>
#include <Eigen/Core>

#include "cairn/core/factor_registry.h"
#include "cairn/core/status.h"
#include "cairn/core/vertex.h"

namespace cairn {

// Tags of the loop-cycle factors of the cycle-space problem (cycle_space_solver.h). Their
// parameter blocks are not vertex poses but edges' relative poses Y_k (same layout and manifold
// as a vertex of that kind: SE2 [x y theta] on SE2Manifold, SE3 [x y z qx qy qz qw] on
// SE3Manifold). In a Factor of these tags:
//   vertices    one entry per step of the cycle, in order: k (>= 0) for the step Y_k, and
//               -(k + 1) for the step Y_k^-1 (the edge traversed against its direction), where k
//               names the k-th relative-pose block of the problem (the solver uses the factor's
//               index in PoseGraph::factors());
//   measurement the reference pose R the product must equal (ambient layout): identity for a
//               loop, a surveyed relative pose for a path equation;
//   information unused (the cycle is a hard constraint), identity of error_size.
// The FactorType declares one vertex kind (the kind of every block); make_cost takes the number of
// blocks from factor.vertices. They are not file factors: parsing one fails.
inline constexpr char kLoopCycleSE2Tag[] = "LOOP_CYCLE_SE2";
inline constexpr char kLoopCycleSE3Tag[] = "LOOP_CYCLE_SE3";

// The loop error e = err(R^-1 * A_1 * ... * A_n), A_i = Y_i or Y_i^-1, with err the relative-pose
// factor's error against identity: SE2 [t, wrap(theta)], SE3 [t, q.vec()] with q.w >= 0. Residual
// = scale * (e + shift) (scale 1, shift 0 unless SetPenalty: the augmented Lagrangian's
// sqrt(mu) * (e + lambda / mu)). Any number of blocks >= 1; analytic Jacobians, O(n).
class LoopCycleCost final : public ceres::CostFunction {
 public:
  // `reference`: AmbientSize(kind) values, or null for the identity.
  LoopCycleCost(VertexKind kind, std::vector<bool> forward, const double* reference = nullptr);

  void SetPenalty(double scale, const Eigen::VectorXd& shift);

  bool Evaluate(double const* const* parameters, double* residuals,
                double** jacobians) const override;

  // The unscaled error and, if `tangent_jacobians` is non-null, the Jacobian with respect to each
  // block's tangent (its manifold's Plus increment): n row-major d x d blocks, d = TangentSize.
  void EvaluateTangent(double const* const* parameters, double* error,
                       double* tangent_jacobians) const;

  VertexKind kind() const { return kind_; }
  int num_steps() const { return static_cast<int>(forward_.size()); }

 private:
  VertexKind kind_;
  std::vector<bool> forward_;
  std::vector<double> reference_;
  double scale_ = 1.0;
  Eigen::VectorXd shift_;
};

// The FactorTypes of kLoopCycleSE2Tag ("loop_cycle_se2") and kLoopCycleSE3Tag
// ("loop_cycle_se3"), see above, registered by RegisterBuiltinFactors.
FactorType LoopCycleSE2Type();
FactorType LoopCycleSE3Type();

// Registers both (RegisterBuiltinFactors registers them already).
Status RegisterLoopCycleFactors(FactorRegistry* registry);

}  // namespace cairn

#endif  // CAIRN_FACTORS_LOOP_CYCLE_H_
