#ifndef CAIRN_TOOLKIT_COVARIANCE_IO_H_
#define CAIRN_TOOLKIT_COVARIANCE_IO_H_

#include <string>
#include <vector>

#include "cairn/core/status.h"
#include "cairn/solvers/covariance.h"

namespace cairn {

// Writes `covariances` as JSON: {"convention": "...", "vertices": [{"id": 7, "kind": "SE3",
// "gauge": false, "covariance": [[...], ...]}, ...]} (rows of the matrix; shortest round-trip
// numbers), through a temporary file renamed into place.
Status WriteCovariancesJson(const std::vector<VertexCovariance>& covariances,
                            const std::string& path);
// The same with the joint covariances of vertex pairs after the vertices: "pairs": [{"first": 3,
// "second": 250, "covariance": [[...], ...]}, ...] (first's rows and columns first).
Status WriteCovariancesJson(const std::vector<VertexCovariance>& covariances,
                            const std::vector<JointCovariance>& pairs, const std::string& path);

}  // namespace cairn

#endif  // CAIRN_TOOLKIT_COVARIANCE_IO_H_
