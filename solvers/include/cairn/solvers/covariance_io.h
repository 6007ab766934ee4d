#ifndef CAIRN_SOLVERS_COVARIANCE_IO_H_
#define CAIRN_SOLVERS_COVARIANCE_IO_H_

#include <string>
#include <vector>

#include "cairn/core/atomic_file.h"
#include "cairn/core/status.h"
#include "cairn/solvers/covariance.h"

namespace cairn {

// Writes `covariances` and the joint covariances of vertex `pairs` as JSON: {"schema_version":
// CAIRN_JSON_SCHEMA_VERSION, "converged": whether the solve that gave the estimate converged,
// "convention": "...", "vertices": [{"id": 7, "kind": "SE3", "gauge": false, "covariance": [[...],
// ...]}, ...], "pairs": [{"first": 3, "second": 250, "covariance": [[...], ...]}, ...]} ("pairs"
// only when there are some; rows of the matrices, first's rows and columns first; shortest
// round-trip numbers), through a temporary file renamed into place.
// With `outputs`, staged there instead (published by its Commit, cairn/core/atomic_file.h).
Status WriteCovariancesJson(const std::vector<VertexCovariance>& covariances,
                            const std::vector<JointCovariance>& pairs, bool converged,
                            const std::string& path, AtomicFileSet* outputs = nullptr);

}  // namespace cairn

#endif  // CAIRN_SOLVERS_COVARIANCE_IO_H_
