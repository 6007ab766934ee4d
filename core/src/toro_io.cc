// TORO / HOG-Man .graph format (read only):
//   VERTEX2 id x y theta
//   EDGE2 i j forward sideward rotate inf_ff inf_fs inf_ss inf_rr inf_fr inf_sr
//   VERTEX3 id x y z roll pitch yaw            (R = Rz(yaw) Ry(pitch) Rx(roll))
//   EDGE3 i j x y z roll pitch yaw + 21 upper-triangular information entries on
//         [x y z roll pitch yaw]
// Lines starting with '#' (e.g. HOG-Man's #LOOP / #SEQUENTIAL markers) are comments.
//
// VERTEX2 / VERTEX3 become the pose variable types VERTEX_SE2 / VERTEX_SE3:QUAT (VertexKind),
// EDGE2 / EDGE3 the registry's relative-pose factor type of that variable type
// (FactorRegistry::FindRelativePoseFactor: g2o's EDGE_SE2 / EDGE_SE3:QUAT when the built-ins are
// registered), whose measurement and information layouts are g2o's. EDGE2's information is
// reordered to [x y theta]. TORO's 3D information is on [t, rpy], g2o's on [t, q.vec()] of the
// error Z^-1 * X. The mapping is  Omega' = J^-T Omega J^-1, J = blockdiag(J_t, J_r):
//  - J_r = d q.vec(Z^-1 * R(rpy)) / d rpy at rpy = rpy(Z): TORO's rotation error read as a
//    difference of roll-pitch-yaw parameters at the measurement. (If a file means the local
//    error rpy(Z^-1 X) instead, as HOG-Man's code computes it, J_r is I/2; the two agree for small
//    roll and pitch, as in the HOG-Man spheres.) J_r is singular at pitch = +-90 degrees: such an
//    edge is rejected with a message.
//  - J_t = I: the translation is taken as already in the measurement frame, as g2o's
//    EdgeSE3Euler reads it.
#include <array>
#include <cmath>
#include <string>

#include <ceres/jet.h>
#include <Eigen/Geometry>
#include <Eigen/LU>

#include "cairn/core/information.h"
#include "cairn/core/text_fields.h"
#include "parsed_graph.h"

namespace cairn::internal {
namespace {

template <typename T>
Eigen::Quaternion<T> QuaternionFromRollPitchYaw(const T& roll, const T& pitch, const T& yaw) {
  using Axis = Eigen::Matrix<T, 3, 1>;
  return Eigen::Quaternion<T>(Eigen::AngleAxis<T>(yaw, Axis::UnitZ())) *
         Eigen::Quaternion<T>(Eigen::AngleAxis<T>(pitch, Axis::UnitY())) *
         Eigen::Quaternion<T>(Eigen::AngleAxis<T>(roll, Axis::UnitX()));
}

// J = d q.vec(Z^-1 R(rpy)) / d rpy at rpy = rpy(Z), with q.w >= 0 (true at the measurement).
Eigen::Matrix3d RollPitchYawToErrorJacobian(const double* rpy) {
  using Jet = ceres::Jet<double, 3>;
  const Eigen::Quaterniond qz = QuaternionFromRollPitchYaw(rpy[0], rpy[1], rpy[2]);
  const Eigen::Quaternion<Jet> q =
      qz.conjugate().cast<Jet>() *
      QuaternionFromRollPitchYaw(Jet(rpy[0], 0), Jet(rpy[1], 1), Jet(rpy[2], 2));
  Eigen::Matrix3d jacobian;
  for (int r = 0; r < 3; ++r) jacobian.row(r) = q.vec()[r].v.transpose();
  return jacobian;
}

Status ParseNumbers(const std::vector<std::string_view>& fields, size_t first, size_t count,
                    double* values) {
  for (size_t i = 0; i < count; ++i)
    CAIRN_RETURN_IF_ERROR(ParseFiniteDouble(fields[first + i], &values[i]));
  return Status::Ok();
}

Status CheckFieldCount(const std::vector<std::string_view>& fields, size_t expected) {
  if (fields.size() == expected) return Status::Ok();
  return Status::InvalidArgument("expected " + std::to_string(expected) +
                                 " fields after the tag, got " + std::to_string(fields.size()));
}

// What starts a VERTEX2 / VERTEX3 line: `count` fields after the tag, the id first.
Status ParseVertexStart(const std::vector<std::string_view>& fields, size_t count, VertexKind kind,
                        Vertex* vertex) {
  CAIRN_RETURN_IF_ERROR(CheckFieldCount(fields, count));
  vertex->tag = VertexKindTag(kind);
  return ParseVertexId(fields[0], &vertex->id);
}

// What starts an EDGE2 / EDGE3 line: `count` fields after the tag, the two vertex ids first.
Status ParseEdgeStart(const std::vector<std::string_view>& fields, size_t count, Factor* factor) {
  CAIRN_RETURN_IF_ERROR(CheckFieldCount(fields, count));
  factor->vertices.resize(2);
  CAIRN_RETURN_IF_ERROR(ParseVertexId(fields[0], &factor->vertices[0]));
  return ParseVertexId(fields[1], &factor->vertices[1]);
}

Status ParseVertex2(const std::vector<std::string_view>& fields, Vertex* vertex) {
  CAIRN_RETURN_IF_ERROR(ParseVertexStart(fields, 4, VertexKind::kSE2, vertex));
  return ParseNumbers(fields, 1, 3, vertex->estimate.data());
}

Status ParseVertex3(const std::vector<std::string_view>& fields, Vertex* vertex) {
  CAIRN_RETURN_IF_ERROR(ParseVertexStart(fields, 7, VertexKind::kSE3, vertex));
  double values[6];
  CAIRN_RETURN_IF_ERROR(ParseNumbers(fields, 1, 6, values));
  const Eigen::Quaterniond q = QuaternionFromRollPitchYaw(values[3], values[4], values[5]);
  for (int i = 0; i < 3; ++i) vertex->estimate[i] = values[i];
  for (int i = 0; i < 4; ++i) vertex->estimate[3 + i] = q.coeffs()[i];
  return Status::Ok();
}

Status ParseEdge2(const std::vector<std::string_view>& fields, Factor* factor) {
  CAIRN_RETURN_IF_ERROR(ParseEdgeStart(fields, 11, factor));
  factor->measurement.resize(3);
  CAIRN_RETURN_IF_ERROR(ParseNumbers(fields, 2, 3, factor->measurement.data()));
  double inf[6];  // ff fs ss rr fr sr
  CAIRN_RETURN_IF_ERROR(ParseNumbers(fields, 5, 6, inf));
  factor->information.resize(3, 3);
  factor->information << inf[0], inf[1], inf[4],  //
      inf[1], inf[2], inf[5],                     //
      inf[4], inf[5], inf[3];
  return Status::Ok();
}

Status ParseEdge3(const std::vector<std::string_view>& fields, Factor* factor) {
  CAIRN_RETURN_IF_ERROR(ParseEdgeStart(fields, 29, factor));
  double pose[6];
  CAIRN_RETURN_IF_ERROR(ParseNumbers(fields, 2, 6, pose));
  double upper[21];
  CAIRN_RETURN_IF_ERROR(ParseNumbers(fields, 8, 21, upper));
  const Eigen::Quaterniond q = QuaternionFromRollPitchYaw(pose[3], pose[4], pose[5]);
  factor->measurement = {pose[0], pose[1], pose[2], q.x(), q.y(), q.z(), q.w()};
  Eigen::Matrix<double, 6, 6> jacobian = Eigen::Matrix<double, 6, 6>::Identity();
  jacobian.bottomRightCorner<3, 3>() = RollPitchYawToErrorJacobian(pose + 3);
  // det J_r = cos(pitch) / 8 (up to sign): roll and yaw coincide at the gimbal lock.
  if (!(std::abs(jacobian.determinant()) > 1e-9)) {
    return Status::InvalidArgument("pitch " + std::to_string(pose[4]) +
                                   " rad is at the roll-pitch-yaw singularity (+-pi/2): its "
                                   "information cannot be mapped to quaternion coordinates");
  }
  const Eigen::Matrix<double, 6, 6> inverse = jacobian.inverse();
  const Eigen::MatrixXd toro_information = UpperTriangleToSymmetric(upper, 6);
  const Eigen::MatrixXd mapped = inverse.transpose() * toro_information * inverse;
  factor->information = 0.5 * mapped + 0.5 * mapped.transpose();  // no overflow near DBL_MAX
  return Status::Ok();
}

// The registry's types for TORO's pose kind: the pose variable type, and the relative-pose
// factor type on it with g2o's layout (measurement = the ambient pose, error = its tangent).
Status FindToroTypes(const FactorRegistry& registry, VertexKind kind, bool need_factor,
                     const FactorType** factor_type) {
  const char* variable_tag = VertexKindTag(kind);
  if (registry.FindVariable(variable_tag) == nullptr) {
    return Status::FailedPrecondition(std::string("needs variable type ") + variable_tag +
                                      ", which is not registered");
  }
  if (!need_factor) return Status::Ok();
  *factor_type = registry.FindRelativePoseFactor(variable_tag);
  if (*factor_type == nullptr) {
    return Status::FailedPrecondition(std::string("needs the relative-pose factor type of ") +
                                      variable_tag +
                                      " (FactorType::relative_pose), and none is registered");
  }
  if ((*factor_type)->measurement_size != AmbientSize(kind) ||
      (*factor_type)->error_size != TangentSize(kind)) {
    return Status::FailedPrecondition(
        "the relative-pose factor type " + (*factor_type)->tag + " of " + variable_tag +
        " does not have g2o's layout (" + std::to_string(AmbientSize(kind)) +
        " measurement values, error size " + std::to_string(TangentSize(kind)) + ")");
  }
  return Status::Ok();
}

}  // namespace

Status ParseToro(std::istream& in, const FactorRegistry& registry, const ReadOptions& options,
                 ParsedGraph* parsed, ReadReport* report) {
  const auto parse_line = [&](const TaggedLine& line, bool* known) {
    const std::string_view tag = line.tag;
    if (tag == "VERTEX2" || tag == "VERTEX3") {
      const VertexKind kind = tag == "VERTEX2" ? VertexKind::kSE2 : VertexKind::kSE3;
      CAIRN_RETURN_IF_ERROR(line.At(FindToroTypes(registry, kind, /*need_factor=*/false, nullptr)));
      ParsedGraph::VertexLine item{Vertex(), line.number, std::string(tag)};
      CAIRN_RETURN_IF_ERROR(
          line.At((kind == VertexKind::kSE2 ? ParseVertex2(line.fields, &item.vertex)
                                            : ParseVertex3(line.fields, &item.vertex))));
      parsed->vertices.push_back(std::move(item));
    } else if (tag == "EDGE2" || tag == "EDGE3") {
      const VertexKind kind = tag == "EDGE2" ? VertexKind::kSE2 : VertexKind::kSE3;
      const FactorType* type = nullptr;
      CAIRN_RETURN_IF_ERROR(line.At(FindToroTypes(registry, kind, /*need_factor=*/true, &type)));
      ParsedGraph::FactorLine item{Factor(), line.number, std::string(tag)};
      CAIRN_RETURN_IF_ERROR(
          line.At((kind == VertexKind::kSE2 ? ParseEdge2(line.fields, &item.factor)
                                            : ParseEdge3(line.fields, &item.factor))));
      item.factor.tag = type->tag;
      parsed->factors.push_back(std::move(item));
    } else {
      *known = false;
    }
    return Status::Ok();
  };
  return ForEachTaggedLine(in, options, parsed, report, parse_line);
}

}  // namespace cairn::internal
