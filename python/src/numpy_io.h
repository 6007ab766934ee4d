#ifndef CAIRN_PYTHON_NUMPY_IO_H_
#define CAIRN_PYTHON_NUMPY_IO_H_

#include <map>
#include <string>
#include <vector>

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <Eigen/Core>

#include "cairn/core/factor.h"
#include "cairn/core/factor_registry.h"
#include "cairn/core/pose_graph.h"
#include "cairn/core/vertex.h"
#include "cairn/solvers/covariance.h"

namespace cairn {
namespace python {

// Conversions between numpy arrays and cairn's values. Python passes poses in cairn's ambient
// layouts: SE2 [x y theta] (radians), SE3 [x y z qx qy qz qw].

// The values of a 1-D array-like (list, tuple, numpy array), converted to double. Raises
// ValueError naming `what` for another shape.
std::vector<double> FlatValues(const pybind11::handle& values, const char* what);

// The estimate `values` for a vertex of variable type `tag` of `registry`: exactly its
// ambient_size values (ValueError otherwise; InvalidArgumentError for an unknown tag).
std::vector<double> EstimateOfType(const FactorRegistry& registry, const std::string& tag,
                                   const pybind11::handle& values);

// A float64 array of `rows` x `cols` (cols 0: 1-D of `rows`) filled from row-major `data`.
pybind11::array_t<double> NewArray(const double* data, pybind11::ssize_t rows,
                                   pybind11::ssize_t cols);

// The pose kind of an ambient pose of `size` values (3: SE2, 7: SE3); ValueError naming `what`
// otherwise.
VertexKind PoseKindOfSize(size_t size, const char* what);

// Pose kinds in Python: "se2", "se3" (ParsePoseKind raises InvalidArgumentError otherwise).
const char* PoseKindName(VertexKind kind);
VertexKind ParsePoseKind(const std::string& name);

// Covariances by vertex id, as Python's {id: array}.
std::map<VertexId, Eigen::MatrixXd> CovariancesById(const std::vector<VertexCovariance>& blocks);

// Factors of the built-in types, checked by the graph they are added to. Tags are chosen by the
// measurement's size: 3 (SE2) or 7 (SE3) values for relative poses and pose priors, 2 or 3 for
// position priors; ValueError otherwise.
Factor RelativePoseFactor(VertexId i, VertexId j, const std::vector<double>& measurement,
                          const Eigen::MatrixXd& information);
Factor PosePriorFactor(VertexId i, const std::vector<double>& pose,
                       const Eigen::MatrixXd& information);
Factor PositionPriorFactor(VertexId i, const std::vector<double>& position,
                           const Eigen::MatrixXd& information);

// The estimates of the graph's pose vertices in vertices() order, as an (N, 3) or (N, 7) array,
// and their ids; FailedPrecondition (raised) when the graph holds poses of both kinds.
pybind11::array_t<double> PoseArray(const PoseGraph& graph);
std::vector<VertexId> PoseIds(const PoseGraph& graph);

}  // namespace python
}  // namespace cairn

#endif  // CAIRN_PYTHON_NUMPY_IO_H_
