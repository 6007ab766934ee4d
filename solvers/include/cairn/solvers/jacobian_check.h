#ifndef CAIRN_SOLVERS_JACOBIAN_CHECK_H_
#define CAIRN_SOLVERS_JACOBIAN_CHECK_H_

#include <cstddef>

#include "cairn/core/pose_graph.h"
#include "cairn/core/status.h"

namespace cairn {

// For users' tests of their own factors (GTSAM's EXPECT_CORRECT_FACTOR_JACOBIANS):
//
//   EXPECT_TRUE(cairn::CheckFactorJacobians(graph, index).ok());
//
// Compares the Jacobians of graph.factors()[factor_index]'s cost (FactorType::make_cost) at the
// graph's current estimates with central numeric differences, both in the tangent spaces of the
// vertices' manifolds (ceres::GradientChecker), so an analytic Jacobian is checked where the
// optimizer uses it. OK when every entry agrees to `relative_precision`; otherwise
// FailedPrecondition with the checker's report (the worst entry first). Also fails when the cost
// does not match its type's declared shape or cannot be evaluated. Check at states away from an
// error's discontinuities (an angle error near +-pi, g2o's SE3 error near a rotation of pi):
// numeric differences near them disagree with any Jacobian.
Status CheckFactorJacobians(const PoseGraph& graph, size_t factor_index,
                            double relative_precision = 1e-6);

}  // namespace cairn

#endif  // CAIRN_SOLVERS_JACOBIAN_CHECK_H_
