// cairn.marginal_covariances, joint_covariances, covariances (both from one factorization, with
// its CovarianceReport) and mahalanobis_squared.
#include <map>
#include <tuple>
#include <utility>
#include <vector>

#include <pybind11/eigen.h>
#include <pybind11/stl.h>

#include "bindings.h"
#include "cairn/solvers/covariance.h"
#include "errors.h"
#include "graph_handle.h"
#include "numpy_io.h"

namespace cairn {
namespace python {

namespace py = pybind11;

namespace {

using JointById = std::map<std::pair<VertexId, VertexId>, Eigen::MatrixXd>;

JointById JointByPair(const std::vector<JointCovariance>& joint) {
  JointById by_pair;
  for (const JointCovariance& entry : joint)
    by_pair[{entry.first, entry.second}] = entry.covariance;
  return by_pair;
}

}  // namespace

void BindCovariance(py::module_& m) {
  py::class_<CovarianceReport>(m, "CovarianceReport", "What a covariance computation took.")
      .def_readonly("seconds", &CovarianceReport::seconds, "everything, problem included")
      .def_readonly("factorization_seconds", &CovarianceReport::factorization_seconds)
      .def_readonly("ordering", &CovarianceReport::ordering, "amd or metis")
      .def_readonly("factor_entries", &CovarianceReport::factor_entries,
                    "scalars stored in the Cholesky factor");

  m.def(
      "marginal_covariances",
      [](const GraphHandle& graph, const std::vector<VertexId>& ids) {
        std::vector<VertexCovariance> covariances;
        ThrowIfError(ComputeMarginalCovariances(graph.graph, ids, &covariances));
        return CovariancesById(covariances);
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
        return JointByPair(joint);
      },
      py::arg("graph"), py::arg("pairs"),
      "Joint covariances [[C_ii C_ij]; [C_ji C_jj]] of vertex pairs, as {(i, j): array}, in the "
      "coordinates of marginal_covariances: what gating a loop closure between i and j needs.");
  m.def(
      "covariances",
      [](const GraphHandle& graph, const std::vector<VertexId>& ids,
         const std::vector<std::pair<VertexId, VertexId>>& pairs) {
        std::vector<VertexCovariance> marginals;
        std::vector<JointCovariance> joint;
        CovarianceReport report;
        ThrowIfError(ComputeCovariances(graph.graph, ids, pairs, {}, &marginals, &joint, &report));
        return std::make_tuple(CovariancesById(marginals), JointByPair(joint), report);
      },
      py::arg("graph"), py::arg("ids") = std::vector<VertexId>(),
      py::arg("pairs") = std::vector<std::pair<VertexId, VertexId>>(),
      "marginal_covariances and joint_covariances from one factorization: (marginals, joint, "
      "CovarianceReport).");
  m.def(
      "mahalanobis_squared",
      [](const Eigen::MatrixXd& covariance, const Eigen::VectorXd& error) {
        if (covariance.rows() != covariance.cols() ||
            (covariance.rows() != 3 && covariance.rows() != 6)) {
          throw py::value_error("covariance must be 3x3 (SE2) or 6x6 (SE3)");
        }
        VertexCovariance block;
        block.kind = covariance.rows() == 3 ? VertexKind::kSE2 : VertexKind::kSE3;
        block.covariance = covariance;
        double distance = 0.0;
        ThrowIfError(MahalanobisSquared(block, error, &distance));
        return distance;
      },
      py::arg("covariance"), py::arg("error"),
      "The squared Mahalanobis distance of a world-frame pose perturbation under a marginal "
      "covariance (coordinates with zero variance, held by the gauge, left out): accept a match "
      "below 14.16 (SE2) or 20.06 (SE3) for a 3-sigma gate.");
}

}  // namespace python
}  // namespace cairn
