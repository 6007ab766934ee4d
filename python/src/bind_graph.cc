// cairn.RobustKernel, cairn.Factor, cairn.PoseGraph.
#include <string>
#include <vector>

#include <pybind11/eigen.h>
#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include "bindings.h"
#include "cairn/core/factor.h"
#include "cairn/core/pose_graph.h"
#include "cairn/core/robust_kernel.h"
#include "cairn/solvers/optimizer.h"
#include "enum_property.h"
#include "errors.h"
#include "fields.h"
#include "graph_handle.h"
#include "numpy_io.h"

namespace cairn {
namespace python {

namespace py = pybind11;

namespace {

const Vertex& VertexOrRaise(const PoseGraph& graph, VertexId id) {
  const Vertex* vertex = graph.FindVertex(id);
  if (vertex == nullptr) ThrowIfError(Status::NotFound("no vertex " + std::to_string(id)));
  return *vertex;
}

void AddFactorTo(GraphHandle& self, Factor factor) {
  ThrowIfError(self.graph.AddFactor(std::move(factor)));
}

void BindRobustKernel(py::module_& m) {
  py::class_<RobustKernel> kernel(m, "RobustKernel", R"doc(
A robust kernel rho(s) on one factor's chi2 s (Ceres' loss convention). `type` is "none",
"huber", "cauchy", "tukey" or "dcs" (Dynamic Covariance Scaling); `width` is in whitened-error
units (the square root of the chi2 where the kernel starts to bend).)doc");
  kernel
      .def(py::init([](const std::string& type, double width) {
             RobustKernel value;
             ThrowIfError(ParseRobustKernelType(type, &value.type).WithPrefix("type"));
             value.width = width;
             ThrowIfError(value.Validate().WithPrefix("width"));
             return value;
           }),
           py::arg("type") = "none", py::arg("width") = RobustKernel().width,
           "Raises InvalidArgumentError for an unknown type or a width that is not positive.")
      .def_readwrite("width", &RobustKernel::width)
      .def("__repr__", [](const RobustKernel& self) {
        return "RobustKernel('" + std::string(RobustKernelTypeName(self.type)) +
               "', width=" + py::repr(py::float_(self.width)).cast<std::string>() + ")";
      });
  DefEnumProperty(kernel, "type", &RobustKernel::type, &ParseRobustKernelType,
                  &RobustKernelTypeName, "none, huber, cauchy, tukey or dcs");
}

void BindFactor(py::module_& m) {
  py::class_<Factor> factor_class(m, "Factor", R"doc(
One measurement: its type's `tag` (e.g. "EDGE_SE2"), the vertex ids it connects (in the order
its type declares), the measurement values (the type's layout), the information matrix
(error_size square, symmetric positive definite) and a robust kernel. Plain data: it is checked
when added to a graph.)doc");
  CAIRN_PY_READWRITE(factor_class, tag, vertices, measurement, information, robust);
  factor_class
      .def(py::init([](std::string tag, std::vector<VertexId> vertices,
                       const py::handle& measurement, Eigen::MatrixXd information,
                       RobustKernel robust) {
             Factor factor;
             factor.tag = std::move(tag);
             factor.vertices = std::move(vertices);
             factor.measurement = FlatValues(measurement, "measurement");
             factor.information = std::move(information);
             factor.robust = robust;
             return factor;
           }),
           py::arg("tag"), py::arg("vertices"), py::arg("measurement"), py::arg("information"),
           py::arg_v("robust", RobustKernel(), "RobustKernel()"),
           "A factor of any registered type; checked when added to a graph.")
      .def("__repr__", [](const Factor& self) {
        return "Factor('" + self.tag +
               "', vertices=" + py::repr(py::cast(self.vertices)).cast<std::string>() + ")";
      });
}

}  // namespace

void BindGraph(py::module_& m) {
  BindRobustKernel(m);
  BindFactor(m);

  py::class_<GraphHandle>(m, "PoseGraph", R"doc(
Vertices (poses, landmarks, a plugin's variables) and factors (measurements). Every addition is
checked (ids, tags, sizes, finite values, positive-definite information) and raises
cairn.InvalidArgumentError (or NotFoundError, FailedPreconditionError) without changing the
graph.

Pose layouts: SE2 [x y theta] (radians), SE3 [x y z qx qy qz qw]. Information matrices are on
the factor's error: SE2 [x y theta], SE3 [t, q.vec()].)doc")
      .def(py::init([](RegistryPtr registry) {
             return GraphHandle(RegistryOrDefault(std::move(registry)));
           }),
           py::arg("registry") = py::none(),
           "An empty graph over `registry` (default: default_registry()).")
      .def_property_readonly(
          "registry", [](const GraphHandle& self) { return self.registry; },
          "The registry of the graph's types.")
      .def(
          "add_pose",
          [](GraphHandle& self, VertexId id, const py::handle& pose, bool fixed) {
            std::vector<double> estimate = FlatValues(pose, "pose");
            const VertexKind kind = PoseKindOfSize(estimate.size(), "pose");
            ThrowIfError(self.graph.AddVertex(id, kind, estimate.data(), fixed));
          },
          py::arg("id"), py::arg("pose"), py::arg("fixed") = false,
          "Adds a pose vertex: 3 values make an SE2 pose, 7 an SE3 pose (the quaternion is "
          "renormalized). `fixed` holds it constant in the optimizer.")
      .def(
          "add_vertex",
          [](GraphHandle& self, VertexId id, const std::string& tag, const py::handle& estimate,
             bool fixed) {
            std::vector<double> values = EstimateOfType(self.graph.registry(), tag, estimate);
            ThrowIfError(self.graph.AddVertex(id, tag, values.data(), fixed));
          },
          py::arg("id"), py::arg("tag"), py::arg("estimate"), py::arg("fixed") = false,
          "Adds a vertex of any registered variable type, e.g. tag 'VERTEX_XY' with [x, y].")
      .def("add_factor", &AddFactorTo, py::arg("factor"), "Adds a factor of any registered type.")
      .def(
          "add_relative_pose",
          [](GraphHandle& self, VertexId i, VertexId j, const py::handle& measurement,
             const Eigen::MatrixXd& information) {
            AddFactorTo(self, RelativePoseFactor(i, j, FlatValues(measurement, "measurement"),
                                                 information));
          },
          py::arg("i"), py::arg("j"), py::arg("measurement"), py::arg("information"),
          "Adds EDGE_SE2 (3 values, 3x3 information) or EDGE_SE3:QUAT (7 values, 6x6): the "
          "pose of j seen from i (X_i^-1 X_j).")
      .def(
          "add_pose_prior",
          [](GraphHandle& self, VertexId i, const py::handle& pose,
             const Eigen::MatrixXd& information) {
            AddFactorTo(self, PosePriorFactor(i, FlatValues(pose, "pose"), information));
          },
          py::arg("i"), py::arg("pose"), py::arg("information"),
          "Adds an absolute pose prior, EDGE_PRIOR_SE2 or EDGE_SE3_PRIOR (world frame).")
      .def(
          "add_position_prior",
          [](GraphHandle& self, VertexId i, const py::handle& position,
             const Eigen::MatrixXd& information) {
            AddFactorTo(self,
                        PositionPriorFactor(i, FlatValues(position, "position"), information));
          },
          py::arg("i"), py::arg("position"), py::arg("information"),
          "Adds an absolute position prior (GPS), EDGE_PRIOR_SE2_XY (2 values) or "
          "EDGE_SE3_XYZ_PRIOR (3 values).")
      .def(
          "remove_vertex",
          [](GraphHandle& self, VertexId id) { ThrowIfError(self.graph.RemoveVertex(id)); },
          py::arg("id"), "Removes a vertex no factor uses.")
      .def(
          "set_fixed",
          [](GraphHandle& self, VertexId id, bool fixed) {
            ThrowIfError(self.graph.SetFixed(id, fixed));
          },
          py::arg("id"), py::arg("fixed") = true,
          "Holds a vertex constant in the optimizer (or frees it with fixed=False).")
      .def(
          "is_fixed",
          [](const GraphHandle& self, VertexId id) { return VertexOrRaise(self.graph, id).fixed; },
          py::arg("id"), "Whether the optimizer holds the vertex constant.")
      .def(
          "set_estimate",
          [](GraphHandle& self, VertexId id, const py::handle& estimate) {
            const Vertex& vertex = VertexOrRaise(self.graph, id);
            std::vector<double> values =
                EstimateOfType(self.graph.registry(), vertex.tag, estimate);
            ThrowIfError(self.graph.SetEstimate(id, values.data()));
          },
          py::arg("id"), py::arg("estimate"), "Sets a vertex's estimate (its type's layout).")
      .def(
          "estimate",
          [](const GraphHandle& self, VertexId id) {
            const Vertex& vertex = VertexOrRaise(self.graph, id);
            const int size = self.graph.VariableTypeOf(vertex).ambient_size;
            return NewArray(vertex.estimate.data(), size, 0);
          },
          py::arg("id"), "A vertex's estimate as a 1-D array (its type's layout).")
      .def(
          "vertex_tag",
          [](const GraphHandle& self, VertexId id) { return VertexOrRaise(self.graph, id).tag; },
          py::arg("id"), "The vertex's variable tag, e.g. 'VERTEX_SE2'.")
      .def(
          "has_vertex",
          [](const GraphHandle& self, VertexId id) { return self.graph.FindVertex(id) != nullptr; },
          py::arg("id"), "Whether the graph holds a vertex `id`.")
      .def(
          "vertex_ids",
          [](const GraphHandle& self) {
            std::vector<VertexId> ids;
            for (const Vertex& vertex : self.graph.vertices()) ids.push_back(vertex.id);
            return ids;
          },
          "Every vertex id, in insertion (file) order.")
      .def(
          "poses", [](const GraphHandle& self) { return PoseArray(self.graph); },
          "The pose vertices' estimates in insertion order: an (N, 3) array for SE2 poses, "
          "(N, 7) for SE3 ([x y z qx qy qz qw]). Landmarks and plugin variables are left out; "
          "pose_ids() gives the rows' ids. Raises for a graph with poses of both kinds.")
      .def(
          "pose_ids", [](const GraphHandle& self) { return PoseIds(self.graph); },
          "The ids of poses()' rows.")
      .def(
          "factors", [](const GraphHandle& self) { return self.graph.factors(); },
          "Copies of the factors, in insertion order.")
      .def_property_readonly("num_vertices",
                             [](const GraphHandle& self) { return self.graph.vertices().size(); })
      .def_property_readonly("num_factors",
                             [](const GraphHandle& self) { return self.graph.factors().size(); })
      .def(
          "connected_components",
          [](const GraphHandle& self) {
            std::vector<std::vector<VertexId>> components;
            for (const std::vector<int>& indices : self.graph.ConnectedComponents()) {
              std::vector<VertexId>& ids = components.emplace_back();
              for (int index : indices) ids.push_back(self.graph.vertices()[index].id);
            }
            return components;
          },
          "Connected components through factors of two or more vertices: lists of ids "
          "(ascending), ordered by their lowest id.")
      .def(
          "set_robust_kernel",
          [](GraphHandle& self, size_t factor_index, const RobustKernel& kernel) {
            ThrowIfError(self.graph.SetRobustKernel(factor_index, kernel));
          },
          py::arg("factor_index"), py::arg("kernel"),
          "Sets the robust kernel of factors()[factor_index].")
      .def(
          "set_loop_closure_robust_kernels",
          [](GraphHandle& self, const RobustKernel& kernel) {
            int count = 0;
            ThrowIfError(SetLoopClosureRobustKernels(kernel, &self.graph, &count));
            return count;
          },
          py::arg("kernel"),
          "Sets `kernel` on every loop closure (a binary factor between non-consecutive ids); "
          "returns how many.")
      .def(
          "chi2",
          [](const GraphHandle& self) {
            double chi2 = 0.0;
            ThrowIfError(ComputeChi2(self.graph, &chi2));
            return chi2;
          },
          "chi2 of the current estimates, g2o's convention (sum of e^T Omega e; robust "
          "kernels not applied).")
      .def(
          "factor_chi2s",
          [](const GraphHandle& self) {
            std::vector<double> chi2s;
            ThrowIfError(ComputeFactorChi2s(self.graph, &chi2s));
            return NewArray(chi2s.data(), static_cast<py::ssize_t>(chi2s.size()), 0);
          },
          "Each factor's chi2, in factor order.")
      .def(
          "copy", [](const GraphHandle& self) { return GraphHandle(self); },
          "A deep copy (sharing the registry).")
      .def("__copy__", [](const GraphHandle& self) { return GraphHandle(self); })
      .def(
          "__deepcopy__", [](const GraphHandle& self, py::dict) { return GraphHandle(self); },
          py::arg("memo"))
      .def("__len__", [](const GraphHandle& self) { return self.graph.vertices().size(); })
      .def("__repr__", [](const GraphHandle& self) {
        return "<cairn.PoseGraph with " + std::to_string(self.graph.vertices().size()) +
               " vertices, " + std::to_string(self.graph.factors().size()) + " factors>";
      });
}

}  // namespace python
}  // namespace cairn
