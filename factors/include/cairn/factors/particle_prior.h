#ifndef CAIRN_FACTORS_PARTICLE_PRIOR_H_
#define CAIRN_FACTORS_PARTICLE_PRIOR_H_

#include <vector>

#include <Eigen/Core>

#include "cairn/core/factor.h"
#include "cairn/core/pose.h"
#include "cairn/core/status.h"
#include "cairn/core/vertex.h"

namespace cairn {

// Absolute priors from a localizer's weighted particle set (Kuemmerle et al.: the information
// of an aerial-image prior is taken from the localizer's particle distribution). Each helper
// fills a Factor of its prior tag on `vertex`, ready for PoseGraph::AddFactor:
//   measurement  the weighted mean Z: the Z minimizing sum_i w_i |e(X_i; Z)|^2 in the factor's
//                own error e (pose_prior.h, position_prior.h). Positions: the weighted
//                arithmetic mean. SE2 headings: the intrinsic (Karcher) mean on the circle,
//                iterated from the circular mean atan2(sum w sin, sum w cos), since the error is
//                the wrapped angle difference. SE3 rotations: Markley's quaternion average
//                (Markley et al., "Averaging quaternions", JGCD 2007), the eigenvector of
//                sum_i w_i q_i q_i^T with the largest eigenvalue, which is exactly the minimizer of
//                sum_i w_i |vec(Z.q^-1 q_i)|^2, the squared rotation error of EDGE_SE3_PRIOR.
//   information  the inverse of the weighted sample covariance of the errors e(X_i; Z) (the
//                factor's error coordinates, i.e. the tangent at the mean), with the unbiased
//                correction for normalized weights: C = sum_i w_i e_i e_i^T / (1 - sum_i w_i^2)
//                (equal weights give the usual 1/(N-1) estimate).
// Weights are relative (any positive scale); zero-weight particles are ignored.
// Errors (the Factor is untouched): non-finite values or zero quaternions in a particle,
// negative or non-finite weights, a zero total weight, fewer than dim + 1 particles with positive
// weight or an effective sample size (sum w)^2 / sum w^2 below dim + 1 (dim = error size),
// headings or rotations without a unique mean (spread evenly around the circle or sphere), or a
// covariance that is singular or ill-conditioned (options.min_eigenvalue_ratio).

struct WeightedPoseSE2 {
  SE2 pose;
  double weight = 1.0;
};

struct WeightedPoseSE3 {
  SE3 pose;
  double weight = 1.0;
};

struct WeightedPosition2 {
  Eigen::Vector2d position = Eigen::Vector2d::Zero();  // metres, world frame
  double weight = 1.0;
};

struct WeightedPosition3 {
  Eigen::Vector3d position = Eigen::Vector3d::Zero();  // metres, world frame
  double weight = 1.0;
};

struct ParticlePriorOptions {
  // Smallest accepted ratio of the covariance's smallest to largest eigenvalue, in (0, 1). Below
  // it the covariance counts as singular: the particles do not spread in every error direction
  // and the inverse would be dominated by rounding. The entries mix units for pose priors
  // (m^2 and rad^2), so the default is loose.
  double min_eigenvalue_ratio = 1e-12;
  Status Validate() const;
};

// Diagnostics of a helper call.
struct ParticlePriorReport {
  int used_particles = 0;              // particles with positive weight
  double effective_sample_size = 0.0;  // (sum w)^2 / sum w^2
  Eigen::MatrixXd covariance;          // C above, error coordinates (m^2, rad^2)
};

// EDGE_PRIOR_SE2 (error [R(theta_z)^T (t - t_z), wrap(theta - theta_z)], dim 3).
Status PosePriorSE2FromParticles(const std::vector<WeightedPoseSE2>& particles, VertexId vertex,
                                 Factor* prior, const ParticlePriorOptions& options = {},
                                 ParticlePriorReport* report = nullptr);
// EDGE_SE3_PRIOR (error [D.t, D.q.vec()] of D = Z^-1 X, dim 6). Quaternions are normalized;
// either sign is fine.
Status PosePriorSE3FromParticles(const std::vector<WeightedPoseSE3>& particles, VertexId vertex,
                                 Factor* prior, const ParticlePriorOptions& options = {},
                                 ParticlePriorReport* report = nullptr);
// EDGE_PRIOR_SE2_XY (error t - z, dim 2).
Status PositionPriorSE2FromParticles(const std::vector<WeightedPosition2>& particles,
                                     VertexId vertex, Factor* prior,
                                     const ParticlePriorOptions& options = {},
                                     ParticlePriorReport* report = nullptr);
// EDGE_SE3_XYZ_PRIOR (error t - z, dim 3).
Status PositionPriorSE3FromParticles(const std::vector<WeightedPosition3>& particles,
                                     VertexId vertex, Factor* prior,
                                     const ParticlePriorOptions& options = {},
                                     ParticlePriorReport* report = nullptr);

}  // namespace cairn

#endif  // CAIRN_FACTORS_PARTICLE_PRIOR_H_
