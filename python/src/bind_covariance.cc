// cairn.marginal_covariances, cairn.joint_covariances.
#include <map>
#include <utility>
#include <vector>

#include <pybind11/eigen.h>
#include <pybind11/stl.h>

#include "bindings.h"
#include "cairn/solvers/covariance.h"
#include "errors.h"
#include "graph_handle.h"

namespace cairn {
namespace python {

namespace py = pybind11;

void BindCovariance(py::module_& m) {
  m.def(
      "marginal_covariances",
      [](const GraphHandle& graph, const std::vector<VertexId>& ids) {
        std::vector<VertexCovariance> covariances;
        ThrowIfError(ComputeMarginalCovariances(graph.graph, ids, &covariances));
        std::map<VertexId, Eigen::MatrixXd> out;
        for (const VertexCovariance& entry : covariances) out[entry.id] = entry.covariance;
        return out;
      },
      py::arg("graph"), py::arg("ids") = std::vector<VertexId>(), R"doc(
Marginal covariances of pose vertices at the current estimates (call it at the optimum), as
{id: array}: 3x3 for SE2, 6x6 for SE3, in world-frame perturbation coordinates (SE2 [dx dy
dtheta], SE3 [dt, dphi] with R_true = Exp(dphi) R), metres and radians. Empty `ids`: every pose
vertex a factor uses. The gauge vertex (held constant) has a zero block. One sparse Cholesky
factorization and its selected inverse, however many ids.)doc");
  m.def(
      "joint_covariances",
      [](const GraphHandle& graph, const std::vector<std::pair<VertexId, VertexId>>& pairs) {
        std::vector<JointCovariance> joint;
        ThrowIfError(ComputeJointCovariances(graph.graph, pairs, &joint));
        std::map<std::pair<VertexId, VertexId>, Eigen::MatrixXd> out;
        for (const JointCovariance& entry : joint) {
          out[{entry.first, entry.second}] = entry.covariance;
        }
        return out;
      },
      py::arg("graph"), py::arg("pairs"),
      "Joint covariances [[C_ii C_ij]; [C_ji C_jj]] of vertex pairs, as {(i, j): array}, in the "
      "coordinates of marginal_covariances: what gating a loop closure between i and j needs.");
}

}  // namespace python
}  // namespace cairn
