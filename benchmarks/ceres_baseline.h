#ifndef CAIRN_BENCHMARKS_CERES_BASELINE_H_
#define CAIRN_BENCHMARKS_CERES_BASELINE_H_

#include <memory>
#include <string>
#include <vector>

#include <ceres/cost_function.h>
#include <Eigen/Core>
#include <Eigen/Geometry>

#include "cairn/core/pose_graph.h"
#include "cairn/core/status.h"
#include "cairn/solvers/optimizer.h"

namespace cairn {
namespace internal {

// A plain Ceres pose-graph solver written the way Ceres' examples/slam/pose_graph_2d and
// pose_graph_3d are, used as the yardstick for cairn's optimizer:
//   2D: three parameter blocks per pose, x, y, yaw (yaw on an angle manifold wrapping to
//       [-pi, pi)); cost blocks (x_a, y_a, yaw_a, x_b, y_b, yaw_b).
//   3D: two parameter blocks per pose, position (Eigen::Vector3d) and rotation
//       (Eigen::Quaterniond on ceres::EigenQuaternionManifold); cost blocks (p_a, q_a, p_b, q_b).
// Unlike the examples, the error is g2o's (the same as cairn's), so both solve the same problem
// and reach the same optimum:
//   SE2: e = [t, wrap(theta)] of Z^-1 * (Xa^-1 * Xb)
//   SE3: e = [t, q.vec()] of Z^-1 * (Xa^-1 * Xb), q's sign chosen so that w >= 0
//   residual = U e with information = U^T U (U the UPPER Cholesky factor).

struct CeresBaselineOptions {
  // The examples' settings: LEVENBERG_MARQUARDT, SPARSE_NORMAL_CHOLESKY, 200 iterations; every
  // other Ceres option at its default. Ceres' default function_tolerance (1e-6) stops the
  // baseline at a slightly higher chi2 than cairn on slowly converging graphs (parking-garage:
  // 2e-4 relative); with tight tolerances both reach the same optimum to ~1e-11.
  int max_num_iterations = 200;
  int num_threads = 1;
};

struct CeresBaselineSummary {
  double initial_chi2 = 0.0;   // 2 * Ceres' initial cost (g2o's convention)
  double final_chi2 = 0.0;     // 2 * Ceres' final cost
  int iterations = 0;          // Ceres iterations, the initial evaluation not counted
  double solve_seconds = 0.0;  // Ceres' total_time_in_seconds (Solve only, no problem building)
  std::string termination;     // CONVERGENCE, NO_CONVERGENCE, ...
  std::vector<IterationRecord> trace;  // chi2 and time after each iteration
};

// Solves the graph's EDGE_SE2 / EDGE_SE3:QUAT factors from the graph's vertex estimates, on the
// baseline's own copy of the poses; the graph is not changed. Gauge as cairn's: per connected
// component its FIX'd vertices are held constant, else its lowest-id vertex. Fails on any other
// factor tag or when Ceres fails.
Status SolveCeresBaseline(const PoseGraph& graph, const CeresBaselineOptions& options,
                          CeresBaselineSummary* summary);

// The baseline's cost functions, for micro-benchmarks. Block layouts as above.
std::unique_ptr<ceres::CostFunction> MakeBaselineSE2Cost(const Eigen::Vector3d& measurement,
                                                         const Eigen::Matrix3d& information);
std::unique_ptr<ceres::CostFunction> MakeBaselineSE3Cost(
    const Eigen::Vector3d& t, const Eigen::Quaterniond& q,
    const Eigen::Matrix<double, 6, 6>& information);

}  // namespace internal
}  // namespace cairn

#endif  // CAIRN_BENCHMARKS_CERES_BASELINE_H_
