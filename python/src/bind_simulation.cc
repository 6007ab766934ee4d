// cairn.simulate, cairn.SimulationOptions, cairn.SimulatedGraph, cairn.ground_truth_graph,
// cairn.plant_outlier_loop_closures.
#include <string>
#include <utility>
#include <vector>

#include <pybind11/stl.h>

#include "bindings.h"
#include "cairn/toolkit/simulation.h"
#include "enum_property.h"
#include "errors.h"
#include "fields.h"
#include "graph_handle.h"
#include "numpy_io.h"

namespace cairn {
namespace python {

namespace py = pybind11;

void BindSimulation(py::module_& m) {
  py::class_<SimulationOptions> options =
      OptionsClass<SimulationOptions>(m, "SimulationOptions", R"doc(
A simulated world: a true trajectory, the loops a detector would find, Gaussian noise on the
right of each true relative pose (metres, radians per axis). Deterministic for a seed. Keyword
arguments set fields.)doc");
  CAIRN_PY_READWRITE(options, pose_count, translation_sigma, rotation_sigma, loop_probability,
                     random_loop_closures, seed);
  options.def_readwrite("poses_per_ring", &SimulationOptions::poses_per_ring, "sphere; 0: sqrt(N)")
      .def_readwrite("levels", &SimulationOptions::levels, "garage: floors")
      .def_readwrite("scale", &SimulationOptions::scale,
                     "metres: sphere radius or step length; 0: the world's default")
      .def_readwrite("outlier_ratio", &SimulationOptions::outlier_ratio,
                     "fraction of loop closures that are wrong, [0, 1)");
  DefEnumProperty(options, "world", &SimulationOptions::world, &ParseWorld, &WorldName,
                  "sphere, grid3d (SE3), manhattan, corridor (SE2), garage (SE3)");

  py::class_<SimulatedGraph>(m, "SimulatedGraph", "The ground truth of a simulated graph.")
      .def_property_readonly("kind",
                             [](const SimulatedGraph& self) { return PoseKindName(self.kind); })
      .def_readonly("ids", &SimulatedGraph::ids, "vertex ids in trajectory order")
      .def_property_readonly(
          "ground_truth",
          [](const SimulatedGraph& self) {
            const int size = AmbientSize(self.kind);
            std::vector<double> values;
            for (const auto& pose : self.ground_truth) {
              values.insert(values.end(), pose.begin(), pose.begin() + size);
            }
            return NewArray(values.data(), static_cast<py::ssize_t>(self.ground_truth.size()),
                            size);
          },
          "true poses, (N, 3) or (N, 7), rows in `ids` order")
      .def_readonly("odometry_factors", &SimulatedGraph::odometry_factors,
                    "factors [0, odometry_factors) join consecutive poses")
      .def_readonly("loop_closures", &SimulatedGraph::loop_closures, "true loop closures")
      .def_readonly("outlier_factors", &SimulatedGraph::outlier_factors,
                    "factor indices of the wrong loop closures");

  m.def(
      "simulate",
      [](const SimulationOptions& options, RegistryPtr registry) {
        GraphHandle graph(RegistryOrDefault(std::move(registry)));
        SimulatedGraph truth;
        ThrowIfError(Simulate(options, &graph.graph, &truth));
        return std::make_pair(std::move(graph), std::move(truth));
      },
      py::arg_v("options", SimulationOptions(), "SimulationOptions()"),
      py::arg("registry") = py::none(),
      "Simulates a graph: returns (PoseGraph, SimulatedGraph). Estimates start at the noisy "
      "odometry composed from the true first pose.");
  m.def(
      "ground_truth_graph",
      [](const SimulatedGraph& truth, RegistryPtr registry) {
        GraphHandle graph(RegistryOrDefault(std::move(registry)));
        ThrowIfError(GroundTruthGraph(truth, graph.registry.get(), &graph.graph));
        return graph;
      },
      py::arg("truth"), py::arg("registry") = py::none(),
      "The ground truth as a graph of vertices only (same ids), e.g. to write or evaluate.");
  m.def(
      "plant_outlier_loop_closures",
      [](GraphHandle& graph, int64_t count, double reach, uint32_t seed) {
        OutlierOptions options;
        options.count = count;
        options.reach = reach;
        options.seed = seed;
        std::vector<size_t> indices;
        ThrowIfError(PlantOutlierLoopClosures(options, &graph.graph, &indices));
        return indices;
      },
      py::arg("graph"), py::arg("count"), py::arg("reach") = OutlierOptions().reach,
      py::arg("seed") = OutlierOptions().seed,
      "Appends `count` wrong loop closures (random pairs, random relative poses within `reach` "
      "metres); returns their factor indices.");
}

}  // namespace python
}  // namespace cairn
