// Shared helpers of the tests of cost functions (tests/factors, tests/examples): evaluating a
// cost, comparing its Jacobians with numeric differences, comparing two costs, and random states.
#ifndef CAIRN_TESTS_COST_TEST_UTIL_H_
#define CAIRN_TESTS_COST_TEST_UTIL_H_

#include <random>
#include <string>
#include <vector>

#include <ceres/cost_function.h>
#include <ceres/gradient_checker.h>
#include <ceres/manifold.h>
#include <Eigen/Cholesky>
#include <Eigen/Core>

#include "builtin_test_util.h"
#include "cairn/core/factor_registry.h"
#include "gtest/gtest.h"

namespace cairn::testing {

// The residuals of `cost` at `parameters` (one pointer per block); a failed evaluation fails the
// test.
inline Eigen::VectorXd Residual(const ceres::CostFunction& cost,
                                const std::vector<const double*>& parameters) {
  Eigen::VectorXd residual(cost.num_residuals());
  EXPECT_TRUE(cost.Evaluate(parameters.data(), residual.data(), nullptr));
  return residual;
}

using RowMajorMatrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

// The residuals and the ambient Jacobian of each block of `cost` at `parameters`.
struct CostEvaluation {
  Eigen::VectorXd residual;
  std::vector<RowMajorMatrix> jacobians;
};

inline CostEvaluation EvaluateWithJacobians(const ceres::CostFunction& cost,
                                            const std::vector<const double*>& parameters) {
  CostEvaluation evaluation;
  evaluation.residual.resize(cost.num_residuals());
  std::vector<double*> jacobians;
  for (const int size : cost.parameter_block_sizes()) {
    evaluation.jacobians.emplace_back(cost.num_residuals(), size);
    jacobians.push_back(evaluation.jacobians.back().data());
  }
  EXPECT_TRUE(cost.Evaluate(parameters.data(), evaluation.residual.data(), jacobians.data()));
  return evaluation;
}

// Expects the Jacobians of `cost` at `parameters` (one pointer per block) to match numeric
// differences (ceres::GradientChecker: Ridders' method, in the tangent spaces of `manifolds`, one
// per block, null for a Euclidean block) to a relative 1e-7; reports the checker's log otherwise.
// `relative_step` is Ridders' first step relative to |x| (Ceres' default 1e-2); a smaller one
// keeps the probes of an angle error near +-pi off the wrap.
inline void ExpectJacobiansMatchNumeric(
    const ceres::CostFunction& cost, const std::vector<const ceres::Manifold*>& manifolds,
    const std::vector<const double*>& parameters,
    double relative_step = ceres::NumericDiffOptions().ridders_relative_initial_step_size) {
  ceres::NumericDiffOptions options;
  options.ridders_relative_initial_step_size = relative_step;
  const ceres::GradientChecker checker(&cost, &manifolds, options);
  // ProbeResults is only filled (and destroyed here) on failure: its Eigen matrices are
  // allocated inside libceres, and under CAIRN_SANITIZE (ASan) Eigen sets
  // EIGEN_MALLOC_ALREADY_ALIGNED=0 in this instrumented code but not in the system libceres,
  // so freeing them here would be a heap-buffer-overflow.
  if (checker.Probe(parameters.data(), 1e-7, nullptr)) return;
  ceres::GradientChecker::ProbeResults results;
  checker.Probe(parameters.data(), 1e-7, &results);
  ADD_FAILURE() << results.error_log;
}

// Expects `cost` to agree with `reference` at `parameters`: the residuals to a relative
// `tolerance`, the Jacobians to a relative `jacobian_tolerance` in the tangent spaces of
// `manifolds` (one per block; null compares the ambient Jacobians).
inline void ExpectCostsAgree(const ceres::CostFunction& cost, const ceres::CostFunction& reference,
                             const std::vector<const double*>& parameters,
                             const std::vector<const ceres::Manifold*>& manifolds, double tolerance,
                             double jacobian_tolerance) {
  const CostEvaluation got = EvaluateWithJacobians(cost, parameters);
  const CostEvaluation expected = EvaluateWithJacobians(reference, parameters);
  ASSERT_EQ(got.residual.size(), expected.residual.size());
  EXPECT_LT((got.residual - expected.residual).cwiseAbs().maxCoeff(),
            tolerance * (1 + expected.residual.norm()));
  for (size_t block = 0; block < parameters.size(); ++block) {
    Eigen::MatrixXd got_jacobian = got.jacobians[block],
                    expected_jacobian = expected.jacobians[block];
    if (manifolds[block] != nullptr) {
      RowMajorMatrix plus(manifolds[block]->AmbientSize(), manifolds[block]->TangentSize());
      ASSERT_TRUE(manifolds[block]->PlusJacobian(parameters[block], plus.data()));
      got_jacobian = got_jacobian * plus;
      expected_jacobian = expected_jacobian * plus;
    }
    EXPECT_LT((got_jacobian - expected_jacobian).cwiseAbs().maxCoeff(),
              jacobian_tolerance * (1 + expected_jacobian.cwiseAbs().maxCoeff()))
        << "block " << block;
  }
}

// Expects `residual` to be the error `e` weighted by the upper Cholesky factor U of
// `information` (information = U^T U), to a relative 1e-10.
inline void ExpectWeightedError(const Eigen::VectorXd& residual, const Eigen::VectorXd& e,
                                const Eigen::MatrixXd& information) {
  const Eigen::MatrixXd u = information.llt().matrixU();
  EXPECT_NEAR((residual - u * e).norm(), 0.0, 1e-10 * (1.0 + e.norm()))
      << "r   " << residual.transpose() << "\nU e " << (u * e).transpose();
}

// The built-in type of `tag`, expected to be an absolute prior on one vertex of `vertex_tag`,
// position-only or not; null (and a failure) when it is not registered.
inline const FactorType* RegisteredPriorType(const char* tag, const char* vertex_tag,
                                             bool position_only) {
  const FactorType* type = BuiltinRegistry().Find(tag);
  EXPECT_NE(type, nullptr) << tag;
  if (type == nullptr) return nullptr;
  EXPECT_TRUE(type->is_absolute);
  EXPECT_EQ(type->position_only, position_only);
  EXPECT_EQ(type->vertex_types, std::vector<std::string>{vertex_tag});
  return type;
}

// A vector of entries uniform in [-half_width, half_width].
inline Eigen::Vector3d RandomVector3(std::mt19937* rng, double half_width) {
  return Eigen::Vector3d(Uniform(rng, -half_width, half_width),
                         Uniform(rng, -half_width, half_width),
                         Uniform(rng, -half_width, half_width));
}

// Negates each quaternion [qx qy qz qw] at `quaternions` with probability 1/2 (the same rotation).
inline void RandomizeQuaternionSigns(std::mt19937* rng, const std::vector<double*>& quaternions) {
  for (double* q : quaternions) {
    if (Uniform(rng, 0, 1) < 0.5) {
      for (int k = 0; k < 4; ++k) q[k] = -q[k];
    }
  }
}

}  // namespace cairn::testing

#endif  // CAIRN_TESTS_COST_TEST_UTIL_H_
