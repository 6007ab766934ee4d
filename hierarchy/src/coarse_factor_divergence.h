#ifndef CAIRN_HIERARCHY_SRC_COARSE_FACTOR_DIVERGENCE_H_
#define CAIRN_HIERARCHY_SRC_COARSE_FACTOR_DIVERGENCE_H_

#include "cairn/core/factor.h"
#include "cairn/core/factor_registry.h"
#include "cairn/core/status.h"

namespace cairn {
namespace internal {

// How far a recomputed coarse factor is from the one it would replace: the Kullback-Leibler
// divergence KL(current || replacement), in nats, of the Gaussians the two state about their
// vertices' relative pose (or, for a prior, its vertex's pose), to first order in the error,
//   0.5 (|e|^2 + sum_i (l_i - 1 - ln l_i)),
// e the replacement's whitened error where `current` holds exactly, l_i the eigenvalues of
// current.information^-1 replacement.information; in the factors' own error coordinates (for
// SE3, g2o's: the rotation error is the quaternion's vector part, half the angle). 0 for equal
// factors; +infinity when they do not describe the same thing (tag, vertices or robust kernel
// differ). Both must be coarse factors: the built-in relative-pose (two vertices) or pose-prior
// (one) tags, measurement and information of the tag's sizes, information positive definite;
// anything else is an InvalidArgument.
Status CoarseFactorDivergence(const FactorRegistry& registry, const Factor& current,
                              const Factor& replacement, double* divergence);

}  // namespace internal
}  // namespace cairn

#endif  // CAIRN_HIERARCHY_SRC_COARSE_FACTOR_DIVERGENCE_H_
