#ifndef CAIRN_HIERARCHY_SRC_COARSE_FACTOR_DIVERGENCE_H_
#define CAIRN_HIERARCHY_SRC_COARSE_FACTOR_DIVERGENCE_H_

#include "cairn/core/factor.h"
#include "cairn/core/factor_registry.h"
#include "cairn/core/status.h"

namespace cairn {
namespace internal {

// How far a recomputed coarse factor is from the one it would replace: the Kullback-Leibler
// divergence (nats) of the Gaussian `replacement` states about its vertices' relative pose (or,
// for a prior, its vertex's pose) from the one `current` states,
//   0.5 (|e|^2 + sum_i (l_i - 1 - ln l_i)),
// e the replacement's whitened error where `current` holds exactly, l_i the eigenvalues of
// current.information^-1 replacement.information. 0 for equal factors; +infinity when they do not
// describe the same thing (tag, vertices or robust kernel differ). Both must be coarse factors
// (the built-in relative-pose or pose-prior tags, information positive definite).
Status CoarseFactorDivergence(const FactorRegistry& registry, const Factor& current,
                              const Factor& replacement, double* divergence);

}  // namespace internal
}  // namespace cairn

#endif  // CAIRN_HIERARCHY_SRC_COARSE_FACTOR_DIVERGENCE_H_
