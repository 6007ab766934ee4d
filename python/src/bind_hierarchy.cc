// cairn.PoseHierarchy (HOG-Man) and its options and reports.
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <tuple>
#include <utility>
#include <vector>

#include <pybind11/eigen.h>
#include <pybind11/stl.h>

#include "bindings.h"
#include "cairn/hierarchy/hierarchy.h"
#include "enum_property.h"
#include "errors.h"
#include "fields.h"
#include "graph_handle.h"
#include "numpy_io.h"

namespace cairn {
namespace python {

namespace py = pybind11;

namespace {

// The hierarchy and the registry it points to, kept alive together.
struct HierarchyHandle {
  RegistryPtr registry;
  std::unique_ptr<PoseHierarchy> hierarchy;
};

// A pose of the hierarchy's kind (its ambient size); ValueError otherwise.
std::vector<double> PoseOf(const HierarchyHandle& self, const py::handle& pose) {
  std::vector<double> estimate = FlatValues(pose, "pose");
  const int size = AmbientSize(self.hierarchy->kind());
  if (static_cast<int>(estimate.size()) != size) {
    throw py::value_error("pose must have " + std::to_string(size) +
                          " values for this hierarchy, got " + std::to_string(estimate.size()));
  }
  return estimate;
}

void CheckLevel(const HierarchyHandle& self, int level) {
  if (level < 0 || level >= self.hierarchy->num_levels()) {
    throw py::index_error("level " + std::to_string(level) + " out of range [0, " +
                          std::to_string(self.hierarchy->num_levels()) + ")");
  }
}

// A method of the hierarchy that reports what it did, as self.<method>() -> HierarchyStepStats.
auto StepStatsOf(Status (PoseHierarchy::*step)(HierarchyStepStats*)) {
  return [step](HierarchyHandle& self) {
    HierarchyStepStats stats;
    ThrowIfError((self.hierarchy.get()->*step)(&stats));
    return stats;
  };
}

void BindOptionsAndReports(py::module_& m) {
  using Options = HierarchyOptions;
  py::class_<Options> options = OptionsClass<Options>(m, "HierarchyOptions", R"doc(
Options of the HOG-Man hierarchy (Grisetti et al., ICRA 2010). Defaults follow the paper but
online: finer propagation thresholds, moved level-0 groups refined, the exact incremental top
level (see the C++ header). Keyword arguments set fields.)doc");
  options.def_readwrite("levels", &Options::levels, "levels including level 0")
      .def_readwrite("group_distance", &Options::group_distance,
                     "per level k -> k+1, hops to a group's representative (empty: default)")
      .def_readwrite("default_group_distance", &Options::default_group_distance)
      .def_readwrite("propagation_translation", &Options::propagation_translation, "metres")
      .def_readwrite("propagation_rotation", &Options::propagation_rotation, "radians");
  CAIRN_PY_READWRITE(
      options, coarse_edge_iterations, final_pass_summarizes_optimum, incremental_top_level,
      top_level_relinearize_threshold, coarse_factor_change, top_level_iterations,
      build_top_level_iterations, online_top_level_tolerance, build_rounds, online_refine_radius,
      online_refine_iterations, refine_moved_from_level, online_refine_max_seeds, refine_radius,
      refine_iterations, relative_chi2_tolerance, consistency_samples, consistency_seed);
  DefValidate(options, "Raises InvalidArgumentError for a field out of range.");

  py::class_<HierarchyStepStats> stats(m, "HierarchyStepStats",
                                       "What one update (or build, refine_around) did.");
  CAIRN_PY_READONLY(stats, new_vertices, new_groups, coarse_edges_recomputed, top_level_optimized,
                    top_level_iterations, top_level_chi2, groups_moved, level0_vertices_moved,
                    refined_vertices, seconds, grouping_seconds, top_level_seconds,
                    propagation_seconds);
}

}  // namespace

void BindHierarchy(py::module_& m) {
  BindOptionsAndReports(m);
  py::class_<HierarchyHandle>(m, "PoseHierarchy", R"doc(
The HOG-Man hierarchy manager. Level 0 is the input graph; a level-k node is a group of
connected level-(k-1) nodes, identified by its representative's id. Online: add_vertex,
add_factor ..., update() once per new pose. Batch: build(graph), then optimize_level0().
`kind` is "se2" or "se3"; the registry must hold the built-in types.)doc")
      .def(py::init(
               [](const std::string& kind, const HierarchyOptions& options, RegistryPtr registry) {
                 HierarchyHandle handle{RegistryOrDefault(std::move(registry)), nullptr};
                 ThrowIfError(PoseHierarchy::Create(options, ParsePoseKind(kind),
                                                    handle.registry.get(), &handle.hierarchy));
                 return handle;
               }),
           py::arg("kind"), py::arg_v("options", HierarchyOptions(), "HierarchyOptions()"),
           py::arg("registry") = py::none(), "An empty hierarchy of `kind` poses ('se2' or 'se3').")
      .def(
          "add_vertex",
          [](HierarchyHandle& self, VertexId id, const py::handle& pose) {
            const std::vector<double> estimate = PoseOf(self, pose);
            ThrowIfError(self.hierarchy->AddVertex(id, estimate.data()));
          },
          py::arg("id"), py::arg("pose"), "Queues a level-0 pose; update() applies it.")
      .def(
          "add_factor",
          [](HierarchyHandle& self, const Factor& factor) {
            ThrowIfError(self.hierarchy->AddFactor(factor));
          },
          py::arg("factor"), "Queues a level-0 factor; update() applies it.")
      .def(
          "add_relative_pose",
          [](HierarchyHandle& self, VertexId i, VertexId j, const py::handle& measurement,
             const Eigen::MatrixXd& information) {
            ThrowIfError(self.hierarchy->AddFactor(
                RelativePoseFactor(i, j, FlatValues(measurement, "measurement"), information)));
          },
          py::arg("i"), py::arg("j"), py::arg("measurement"), py::arg("information"),
          "Queues a level-0 EDGE_SE2 / EDGE_SE3:QUAT factor; update() applies it.")
      .def("update", StepStatsOf(&PoseHierarchy::Update),
           "Applies the queued insertions: groups them, recomputes the changed coarse edges, "
           "updates the top level (incremental_top_level: the exact incremental optimizer; "
           "else Gauss-Newton when its chi2 rose), propagates corrections down and refines "
           "where they land. The stats' top_level_chi2 is NaN with incremental_top_level.")
      .def(
          "build",
          [](HierarchyHandle& self, const GraphHandle& graph) {
            HierarchyStepStats stats;
            ThrowIfError(self.hierarchy->Build(graph.graph, &stats));
            return stats;
          },
          py::arg("graph"), "Batch: builds the hierarchy of a whole graph into an empty one.")
      .def(
          "refine_around",
          [](HierarchyHandle& self, VertexId id, int radius) {
            HierarchyStepStats stats;
            ThrowIfError(self.hierarchy->RefineAround(id, radius, &stats));
            return stats;
          },
          py::arg("id"), py::arg("radius") = -1,
          "Optimizes the level-0 region within `radius` hops of `id` (negative: the option's "
          "refine_radius).")
      .def("propagate_corrections", StepStatsOf(&PoseHierarchy::PropagateCorrections),
           "Compares every coarse node with its representative one level down, top to bottom, "
           "and moves groups rigidly where the propagation thresholds are crossed.")
      .def(
          "set_node_pose",
          [](HierarchyHandle& self, int level, VertexId id, const py::handle& pose) {
            CheckLevel(self, level);
            const std::vector<double> estimate = PoseOf(self, pose);
            ThrowIfError(self.hierarchy->SetNodePose(level, id, estimate.data()));
          },
          py::arg("level"), py::arg("id"), py::arg("pose"),
          "Sets a node's pose at `level` (e.g. a relocalized coarse node) without propagating.")
      .def_property_readonly(
          "options", [](const HierarchyHandle& self) { return self.hierarchy->options(); },
          "A copy of the hierarchy's options.")
      .def(
          "optimize_level0",
          [](HierarchyHandle& self, const OptimizerOptions& options) {
            OptimizerSummary summary;
            ThrowIfError(self.hierarchy->OptimizeLevel0(options, &summary));
            return summary;
          },
          py::arg_v("options", OptimizerOptions(), "OptimizerOptions()"),
          "Final full pass: optimizes level 0 as a whole, then recomputes every coarse level.")
      .def_property_readonly(
          "num_levels", [](const HierarchyHandle& self) { return self.hierarchy->num_levels(); })
      .def_property_readonly(
          "kind", [](const HierarchyHandle& self) { return PoseKindName(self.hierarchy->kind()); })
      .def(
          "num_nodes",
          [](const HierarchyHandle& self, int level) {
            CheckLevel(self, level);
            return self.hierarchy->num_nodes(level);
          },
          py::arg("level"), "Nodes at `level` (0: the input vertices).")
      .def(
          "level",
          [](const HierarchyHandle& self, int level) {
            CheckLevel(self, level);
            GraphHandle graph(self.registry);
            graph.graph = self.hierarchy->level(level);
            return graph;
          },
          py::arg("level"),
          "A copy of level k as a PoseGraph (k > 0: coarse nodes, coarse edges and priors).")
      .def(
          "node_estimate",
          [](const HierarchyHandle& self, int level, VertexId id) {
            CheckLevel(self, level);
            const double* estimate = self.hierarchy->NodeEstimate(level, id);
            if (estimate == nullptr) {
              ThrowIfError(Status::NotFound("no node " + std::to_string(id) + " at level " +
                                            std::to_string(level)));
            }
            return NewArray(estimate, AmbientSize(self.hierarchy->kind()), 0);
          },
          py::arg("level"), py::arg("id"),
          "The pose of node `id` at `level` (coarse nodes carry their representative's id).")
      .def(
          "groups",
          [](const HierarchyHandle& self, int level) {
            CheckLevel(self, level);
            std::vector<std::tuple<VertexId, VertexId, int>> groups;
            for (const GroupMembership& entry : self.hierarchy->Groups(level)) {
              groups.emplace_back(entry.node, entry.group, entry.hops_to_representative);
            }
            return groups;
          },
          py::arg("level"),
          "For every node of `level` below the top: (node, its group at level + 1, hops to the "
          "group's representative).")
      .def(
          "group_members",
          [](const HierarchyHandle& self, int level, VertexId group) {
            CheckLevel(self, level);
            return self.hierarchy->GroupMembers(level, group);
          },
          py::arg("level"), py::arg("group"), "Members (level ids) of a group at level + 1.")
      .def(
          "ancestor_at",
          [](const HierarchyHandle& self, VertexId id, int level) -> std::optional<VertexId> {
            VertexId ancestor = 0;
            if (!self.hierarchy->AncestorAt(id, level, &ancestor)) return std::nullopt;
            return ancestor;
          },
          py::arg("id"), py::arg("level"),
          "The coarse node at `level` holding level-0 vertex `id`, or None.")
      .def(
          "level_covariances",
          [](const HierarchyHandle& self, int level, const std::vector<VertexId>& ids) {
            CheckLevel(self, level);
            std::vector<VertexCovariance> covariances;
            ThrowIfError(self.hierarchy->ComputeLevelCovariances(level, ids, &covariances));
            return CovariancesById(covariances);
          },
          py::arg("level"), py::arg("ids") = std::vector<VertexId>(),
          "Marginal covariances of level-k nodes from level k alone, as {id: array}.");
}

}  // namespace python
}  // namespace cairn
