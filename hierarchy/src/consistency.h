#ifndef CAIRN_HIERARCHY_SRC_CONSISTENCY_H_
#define CAIRN_HIERARCHY_SRC_CONSISTENCY_H_

#include <random>

#include <Eigen/Core>

#include "cairn/core/pose_graph.h"
#include "cairn/core/status.h"
#include "cairn/hierarchy/hierarchy.h"
#include "cairn/hierarchy/hierarchy_options.h"
#include "cairn/solvers/optimizer.h"

namespace cairn {
namespace internal {

// The 3-sigma probability, erf(3 / sqrt(2)) = 0.99730020...
double ThreeSigmaProbability();

// Monte Carlo comparison of two zero-mean Gaussians' 3-sigma ellipsoids (see ConsistencyEntry):
// fraction of `samples` draws of N(0, full) outside the coarse ellipsoid, and of uniform draws in
// the coarse ellipsoid outside the full one. Fails if a covariance is not positive definite.
Status CompareEllipsoids(const Eigen::MatrixXd& full, const Eigen::MatrixXd& coarse, int samples,
                         std::mt19937_64* rng, double* full_mass_outside_coarse,
                         double* coarse_volume_outside_full);

// PoseHierarchy::ComputeConsistencyReport on copies of level 0 (`full`) and level `level`.
Status CompareWithFullProblem(const PoseGraph& full, const PoseGraph& coarse, int level,
                              const HierarchyOptions& options, const OptimizerOptions& full_options,
                              ConsistencyReport* report);

}  // namespace internal
}  // namespace cairn

#endif  // CAIRN_HIERARCHY_SRC_CONSISTENCY_H_
