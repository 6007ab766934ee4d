#include "numpy_io.h"

#include <cstring>
#include <optional>

#include "cairn/factors/pose_prior.h"
#include "cairn/factors/position_prior.h"
#include "cairn/factors/relative_pose_se2.h"
#include "cairn/factors/relative_pose_se3.h"
#include "errors.h"

namespace cairn {
namespace python {

namespace py = pybind11;

std::vector<double> FlatValues(const py::handle& values, const char* what) {
  // Real numbers only: numpy would turn booleans into 0/1 and drop imaginary parts.
  if (py::isinstance<py::array>(values)) {
    const char kind = py::reinterpret_borrow<py::array>(values).dtype().kind();
    if (kind != 'i' && kind != 'u' && kind != 'f') {
      throw py::value_error(std::string(what) + " must hold real numbers (dtype kind '" +
                            std::string(1, kind) + "')");
    }
  }
  py::array_t<double, py::array::c_style | py::array::forcecast> array;
  try {
    array = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(values);
  } catch (const py::error_already_set&) {
    array = {};
  }
  if (!array || array.ndim() != 1) {
    throw py::value_error(std::string(what) + " must be a 1-D sequence of numbers");
  }
  return std::vector<double>(array.data(), array.data() + array.size());
}

std::vector<double> EstimateOfType(const FactorRegistry& registry, const std::string& tag,
                                   const py::handle& values) {
  std::vector<double> estimate = FlatValues(values, "estimate");
  const VariableType* type = registry.FindVariable(tag);
  if (type == nullptr) ThrowIfError(Status::InvalidArgument("unknown variable tag '" + tag + "'"));
  if (static_cast<int>(estimate.size()) != type->ambient_size) {
    throw py::value_error("estimate of a " + tag + " vertex must have " +
                          std::to_string(type->ambient_size) + " values, got " +
                          std::to_string(estimate.size()));
  }
  return estimate;
}

py::array_t<double> NewArray(const double* data, py::ssize_t rows, py::ssize_t cols) {
  py::array_t<double> array =
      cols == 0 ? py::array_t<double>(rows) : py::array_t<double>({rows, cols});
  const py::ssize_t count = cols == 0 ? rows : rows * cols;
  if (count > 0) std::memcpy(array.mutable_data(), data, sizeof(double) * count);
  return array;
}

VertexKind PoseKindOfSize(size_t size, const char* what) {
  if (size == 3) return VertexKind::kSE2;
  if (size == 7) return VertexKind::kSE3;
  throw py::value_error(std::string(what) +
                        " must have 3 values (SE2: x y theta) or 7 (SE3: x y z qx qy qz qw), got " +
                        std::to_string(size));
}

const char* PoseKindName(VertexKind kind) { return kind == VertexKind::kSE2 ? "se2" : "se3"; }

VertexKind ParsePoseKind(const std::string& name) {
  if (name == "se2") return VertexKind::kSE2;
  if (name == "se3") return VertexKind::kSE3;
  ThrowIfError(Status::InvalidArgument("kind: unknown value '" + name + "' (expected se2, se3)"));
  return VertexKind::kSE2;
}

std::map<VertexId, Eigen::MatrixXd> CovariancesById(const std::vector<VertexCovariance>& blocks) {
  std::map<VertexId, Eigen::MatrixXd> by_id;
  for (const VertexCovariance& block : blocks) by_id[block.id] = block.covariance;
  return by_id;
}

Factor RelativePoseFactor(VertexId i, VertexId j, const std::vector<double>& measurement,
                          const Eigen::MatrixXd& information) {
  const VertexKind kind = PoseKindOfSize(measurement.size(), "measurement");
  return MakeFactor(kind == VertexKind::kSE2 ? kRelativePoseSE2Tag : kRelativePoseSE3Tag, {i, j},
                    measurement, information);
}

Factor PosePriorFactor(VertexId i, const std::vector<double>& pose,
                       const Eigen::MatrixXd& information) {
  const VertexKind kind = PoseKindOfSize(pose.size(), "pose");
  return MakeFactor(kind == VertexKind::kSE2 ? kPosePriorSE2Tag : kPosePriorSE3Tag, {i}, pose,
                    information);
}

Factor PositionPriorFactor(VertexId i, const std::vector<double>& position,
                           const Eigen::MatrixXd& information) {
  if (position.size() != 2 && position.size() != 3) {
    throw py::value_error("position must have 2 values (SE2) or 3 (SE3), got " +
                          std::to_string(position.size()));
  }
  return MakeFactor(position.size() == 2 ? kPositionPriorSE2Tag : kPositionPriorSE3Tag, {i},
                    position, information);
}

namespace {

// The kind shared by every pose vertex (none: SE2, so an empty graph gives (0, 3)).
VertexKind PoseKindOfGraph(const PoseGraph& graph) {
  std::optional<VertexKind> kind;
  for (const Vertex& vertex : graph.vertices()) {
    VertexKind this_kind;
    if (!PoseKindOfTag(vertex.tag, &this_kind)) continue;
    if (kind && *kind != this_kind) {
      ThrowIfError(Status::FailedPrecondition(
          "poses() needs poses of one kind, the graph holds SE2 and SE3 poses (vertex " +
          std::to_string(vertex.id) + ")"));
    }
    kind = this_kind;
  }
  return kind.value_or(VertexKind::kSE2);
}

}  // namespace

py::array_t<double> PoseArray(const PoseGraph& graph) {
  const VertexKind kind = PoseKindOfGraph(graph);
  const int size = AmbientSize(kind);
  std::vector<double> values;
  for (const Vertex& vertex : graph.vertices()) {
    if (!IsPoseOfKind(vertex, kind)) continue;
    values.insert(values.end(), vertex.estimate.begin(), vertex.estimate.begin() + size);
  }
  return NewArray(values.data(), static_cast<py::ssize_t>(values.size() / size), size);
}

std::vector<VertexId> PoseIds(const PoseGraph& graph) {
  const VertexKind kind = PoseKindOfGraph(graph);
  std::vector<VertexId> ids;
  for (const Vertex& vertex : graph.vertices()) {
    if (IsPoseOfKind(vertex, kind)) ids.push_back(vertex.id);
  }
  return ids;
}

}  // namespace python
}  // namespace cairn
