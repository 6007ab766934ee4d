#ifndef CAIRN_BENCHMARKS_REFERENCE_FACTORIZATION_H_
#define CAIRN_BENCHMARKS_REFERENCE_FACTORIZATION_H_

#include "cairn/core/pose_graph.h"
#include "cairn/core/status.h"

namespace cairn {
namespace internal {

// One CHOLMOD supernodal factorization of the normal equations J^T J of `graph` at its
// estimates (the problem Optimize solves: same gauge, tangent coordinates) under CHOLMOD's
// nested dissection (NESDIS): the yardstick for a solver iteration's linear algebra.
struct ReferenceFactorization {
  int rows = 0;                  // scalar size of J^T J
  double seconds = 0.0;          // cholmod_factorize alone (numeric, supernodal), wall
  double analyze_seconds = 0.0;  // ordering and symbolic analysis
  double flops = 0.0;            // CHOLMOD's flop count for the factor
  double factor_nonzeros = 0.0;
};

Status TimeReferenceFactorization(const PoseGraph& graph, ReferenceFactorization* out);

}  // namespace internal
}  // namespace cairn

#endif  // CAIRN_BENCHMARKS_REFERENCE_FACTORIZATION_H_
