// Trajectories and their evaluation: cairn.Trajectory, read_trajectory, write_tum, ate, rpe.
#include <string>
#include <vector>

#include <pybind11/eigen.h>
#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include "bindings.h"
#include "cairn/toolkit/trajectory.h"
#include "cairn/toolkit/trajectory_evaluation.h"
#include "errors.h"
#include "fields.h"
#include "graph_handle.h"
#include "numpy_io.h"

namespace cairn {
namespace python {

namespace py = pybind11;

namespace {

// A Trajectory, or a PoseGraph's pose vertices as one (timestamp = id).
Trajectory TrajectoryOf(const py::handle& value, const char* what) {
  if (py::isinstance<GraphHandle>(value)) {
    return TrajectoryFromGraph(value.cast<const GraphHandle&>().graph);
  }
  if (py::isinstance<Trajectory>(value)) return value.cast<Trajectory>();
  throw py::type_error(std::string(what) + " must be a cairn.Trajectory or a cairn.PoseGraph");
}

Trajectory MakeTrajectory(
    const std::vector<double>& timestamps,
    const py::array_t<double, py::array::c_style | py::array::forcecast>& poses,
    const std::vector<VertexId>& ids) {
  if (poses.ndim() != 2 || poses.shape(1) != 7) {
    throw py::value_error("poses must be an (N, 7) array [x y z qx qy qz qw]");
  }
  const size_t count = static_cast<size_t>(poses.shape(0));
  if (timestamps.size() != count || (!ids.empty() && ids.size() != count)) {
    throw py::value_error("timestamps (and ids, when given) must have one entry per pose");
  }
  Trajectory trajectory;
  for (size_t i = 0; i < count; ++i) {
    StampedPose pose;
    pose.timestamp = timestamps[i];
    pose.id = ids.empty() ? static_cast<VertexId>(i) : ids[i];
    pose.pose = SE3::FromArray(poses.data(i, 0));
    trajectory.poses.push_back(pose);
  }
  ThrowIfError(CheckTrajectory(trajectory));
  return trajectory;
}

// The pose pairs of two trajectories or graphs, by id or by timestamp.
std::vector<PosePair> Associate(const py::handle& estimate_value,
                                const py::handle& groundtruth_value, const std::string& association,
                                double max_difference) {
  const Trajectory estimate = TrajectoryOf(estimate_value, "estimate");
  const Trajectory groundtruth = TrajectoryOf(groundtruth_value, "groundtruth");
  std::vector<PosePair> pairs;
  if (association == "id") {
    ThrowIfError(AssociateById(estimate, groundtruth, &pairs));
  } else if (association == "timestamp") {
    ThrowIfError(AssociateByTimestamp(estimate, groundtruth, max_difference, &pairs));
  } else {
    ThrowIfError(Status::InvalidArgument("association: unknown value '" + association +
                                         "' (expected id, timestamp)"));
  }
  return pairs;
}

AlignmentType AlignmentOf(const std::string& name) {
  AlignmentType type;
  ThrowIfError(ParseAlignmentType(name, &type).WithPrefix("alignment"));
  return type;
}

py::array_t<double> ArrayOf(const std::vector<double>& values) {
  return NewArray(values.data(), static_cast<py::ssize_t>(values.size()), 0);
}

void BindResults(py::module_& m) {
  py::class_<Alignment> alignment(
      m, "Alignment",
      "x_gt = scale * rotation @ x_est + translation (estimate into the ground-truth frame).");
  CAIRN_PY_READONLY(alignment, rotation, translation, scale);
  alignment.def_property_readonly("rotation_angle", &Alignment::RotationAngle, "radians");

  py::class_<ErrorStatistics> statistics(m, "ErrorStatistics",
                                         "Summary of per-pose errors (std and median as numpy's).");
  CAIRN_PY_READONLY(statistics, count, rmse, mean, median, std, min, max);

  py::class_<AteResult>(m, "AteResult", "Absolute trajectory error (metres).")
      .def_readonly("alignment", &AteResult::alignment)
      .def_property_readonly("errors", [](const AteResult& self) { return ArrayOf(self.errors); })
      .def_readonly("statistics", &AteResult::statistics)
      .def_property_readonly("rmse", [](const AteResult& self) { return self.statistics.rmse; });

  py::class_<RpeResult>(m, "RpeResult", "Relative pose error over `delta` poses.")
      .def_readonly("delta", &RpeResult::delta)
      .def_property_readonly("translation_errors",
                             [](const RpeResult& self) { return ArrayOf(self.translation_errors); })
      .def_property_readonly("rotation_errors",
                             [](const RpeResult& self) { return ArrayOf(self.rotation_errors); })
      .def_readonly("translation", &RpeResult::translation, "metres")
      .def_readonly("rotation", &RpeResult::rotation, "radians");
}

}  // namespace

void BindEvaluation(py::module_& m) {
  py::class_<Trajectory>(m, "Trajectory", R"doc(
Poses with timestamps, strictly increasing (TUM: seconds; from a graph: the vertex id). SE2 poses
are lifted to SE3 (z = 0, yaw about +z).)doc")
      .def(py::init(&MakeTrajectory), py::arg("timestamps"), py::arg("poses"),
           py::arg("ids") = std::vector<VertexId>(),
           "From timestamps and an (N, 7) array [x y z qx qy qz qw]; ids default to 0..N-1.")
      .def_static(
          "from_graph", [](const GraphHandle& graph) { return TrajectoryFromGraph(graph.graph); },
          py::arg("graph"), "The graph's pose vertices in id order, timestamp = id.")
      .def_property_readonly("timestamps",
                             [](const Trajectory& self) {
                               std::vector<double> values;
                               for (const StampedPose& pose : self.poses)
                                 values.push_back(pose.timestamp);
                               return ArrayOf(values);
                             })
      .def_property_readonly("ids",
                             [](const Trajectory& self) {
                               std::vector<VertexId> ids;
                               for (const StampedPose& pose : self.poses) ids.push_back(pose.id);
                               return ids;
                             })
      .def_property_readonly(
          "poses",
          [](const Trajectory& self) {
            std::vector<double> values(self.poses.size() * 7);
            for (size_t i = 0; i < self.poses.size(); ++i) {
              self.poses[i].pose.ToArray(values.data() + 7 * i);
            }
            return NewArray(values.data(), static_cast<py::ssize_t>(self.poses.size()), 7);
          },
          "(N, 7) array [x y z qx qy qz qw]")
      .def("__len__", [](const Trajectory& self) { return self.poses.size(); });

  BindResults(m);

  m.def(
      "read_trajectory",
      [](const std::string& path, const std::string& format) {
        TrajectoryFormat parsed;
        ThrowIfError(ParseTrajectoryFormat(format, &parsed).WithPrefix("format"));
        Trajectory trajectory;
        ThrowIfError(ReadTrajectory(path, parsed, &trajectory));
        return trajectory;
      },
      py::arg("path"), py::arg("format") = "auto",
      "Reads a TUM file (timestamp tx ty tz qx qy qz qw) or a g2o file's pose vertices; "
      "format auto (by extension: .tum/.txt, .g2o), tum or g2o.");
  m.def(
      "write_tum",
      [](const py::handle& trajectory, const std::string& path) {
        ThrowIfError(WriteTum(path, TrajectoryOf(trajectory, "trajectory")));
      },
      py::arg("trajectory"), py::arg("path"),
      "Writes a Trajectory or a PoseGraph's poses in TUM format (atomically).");
  m.def(
      "ate",
      [](const py::handle& estimate, const py::handle& groundtruth, const std::string& alignment,
         const std::string& association, double max_difference) {
        const std::vector<PosePair> pairs =
            Associate(estimate, groundtruth, association, max_difference);
        AteResult result;
        ThrowIfError(ComputeAte(pairs, AlignmentOf(alignment), &result));
        return result;
      },
      py::arg("estimate"), py::arg("groundtruth"), py::arg("alignment") = "se3",
      py::arg("association") = "id", py::arg("max_difference") = 0.02, R"doc(
Absolute trajectory error (TUM's evaluate_ate): `estimate` and `groundtruth` are Trajectory or
PoseGraph; alignment none, se3 or sim3 (Umeyama); association by id or by timestamp (within
max_difference seconds).)doc");
  m.def(
      "rpe",
      [](const py::handle& estimate, const py::handle& groundtruth, int delta,
         const std::string& alignment, const std::string& association, double max_difference) {
        const std::vector<PosePair> pairs =
            Associate(estimate, groundtruth, association, max_difference);
        Alignment aligned;
        ThrowIfError(AlignTrajectories(pairs, AlignmentOf(alignment), &aligned));
        RpeResult result;
        ThrowIfError(ComputeRpe(pairs, delta, aligned, &result));
        return result;
      },
      py::arg("estimate"), py::arg("groundtruth"), py::arg("delta") = 1,
      py::arg("alignment") = "none", py::arg("association") = "id",
      py::arg("max_difference") = 0.02,
      "Relative pose error over `delta` poses (TUM's evaluate_rpe); a rigid alignment leaves "
      "it unchanged, sim3 scales the estimate's relative translations.");
}

}  // namespace python
}  // namespace cairn
