#include "cairn/core/factor_registry.h"

#include <cmath>
#include <string>
#include <utility>

#include "cairn/core/information.h"
#include "cairn/core/text_fields.h"

namespace cairn {

namespace {

// A tag the g2o reader can tell apart from its own keywords and comments: one word, no '#'
// start, not FIX or PARAMS_SE3OFFSET.
bool IsUsableTag(const std::string& tag) {
  return !tag.empty() && tag.find_first_of(" \t\r\n") == std::string::npos && tag.front() != '#' &&
         tag != "FIX" && tag != "PARAMS_SE3OFFSET";
}

// Whether a `kind` ("factor" or "variable") type called `name` may register `tag`: not empty,
// and taken neither by a type of its own kind (`same`) nor by one of the `other_kind` (`other`).
template <typename SameTypes, typename OtherTypes>
Status CheckNewTag(const std::string& kind, const std::string& other_kind, const std::string& tag,
                   const std::string& name, const SameTypes& same, const OtherTypes& other) {
  if (tag.empty()) return Status::InvalidArgument(kind + " type '" + name + "' has an empty tag");
  if (same.count(tag) != 0) {
    return Status::InvalidArgument(kind + " tag '" + tag + "' is already registered (by '" +
                                   same.at(tag).name + "')");
  }
  if (other.count(tag) != 0) {
    return Status::InvalidArgument(kind + " tag '" + tag + "' is already registered (by " +
                                   other_kind + " type '" + other.at(tag).name + "')");
  }
  return Status::Ok();
}

}  // namespace

Status FactorRegistry::Register(FactorType type) {
  CAIRN_RETURN_IF_ERROR(CheckNewTag("factor", "variable", type.tag, type.name, types_, variables_));
  if (!type.make_cost)
    return Status::InvalidArgument("factor type '" + type.tag + "' has no make_cost");
  if (type.vertex_types.empty()) {
    return Status::InvalidArgument("factor type '" + type.tag + "' connects no vertex");
  }
  for (const std::string& vertex_type : type.vertex_types) {
    if (vertex_type.empty()) {
      return Status::InvalidArgument("factor type '" + type.tag + "' has an empty vertex type tag");
    }
  }
  if (type.error_size <= 0 || type.error_size > kMaxFactorErrorSize || type.measurement_size < 0 ||
      type.measurement_size > kMaxFactorMeasurementSize ||
      type.vertex_types.size() > static_cast<size_t>(kMaxFactorVertices)) {
    return Status::InvalidArgument("factor type '" + type.tag +
                                   "' has invalid sizes (error_size 1.." +
                                   std::to_string(kMaxFactorErrorSize) + ", measurement_size 0.." +
                                   std::to_string(kMaxFactorMeasurementSize) + ", at most " +
                                   std::to_string(kMaxFactorVertices) + " vertices)");
  }
  // The pose tags stay reserved even before their variable types are registered.
  if (!IsUsableTag(type.tag) || type.tag == kVertexSE2Tag || type.tag == kVertexSE3Tag) {
    return Status::InvalidArgument("factor tag '" + type.tag +
                                   "' is reserved or not a single word (no '#' start)");
  }
  if (type.position_only && (!type.is_absolute || type.vertex_types.size() != 1)) {
    return Status::InvalidArgument("factor type '" + type.tag +
                                   "' is position_only but not a unary absolute factor");
  }
  if (type.predict_absolute && (!type.is_absolute || type.vertex_types.size() != 1)) {
    return Status::InvalidArgument("factor type '" + type.tag +
                                   "' has predict_absolute but is not a unary absolute factor");
  }
  if (type.relative_pose && (type.is_absolute || type.vertex_types.size() != 2 ||
                             type.vertex_types[0] != type.vertex_types[1])) {
    return Status::InvalidArgument(
        "factor type '" + type.tag +
        "' is relative_pose but not binary between two vertices of one type");
  }
  if (type.parse && !type.write) {
    return Status::InvalidArgument("factor type '" + type.tag + "' overrides parse but not write");
  }
  const std::string tag = type.tag;
  if (type.relative_pose) relative_pose_of_.emplace(type.vertex_types[0], tag);  // the first stays
  types_.emplace(tag, std::move(type));
  return Status::Ok();
}

Status FactorRegistry::Register(VariableType type) {
  CAIRN_RETURN_IF_ERROR(CheckNewTag("variable", "factor", type.tag, type.name, variables_, types_));
  if (!IsUsableTag(type.tag)) {
    return Status::InvalidArgument("variable tag '" + type.tag +
                                   "' is reserved or not a single word (no '#' start)");
  }
  if (type.ambient_size < 1 || type.ambient_size > kMaxVertexAmbientSize || type.tangent_size < 1 ||
      type.tangent_size > type.ambient_size) {
    return Status::InvalidArgument(
        "variable type '" + type.tag + "' has invalid sizes (ambient_size 1.." +
        std::to_string(kMaxVertexAmbientSize) + ", tangent_size 1..ambient_size)");
  }
  if (type.manifold != nullptr ? type.manifold->AmbientSize() != type.ambient_size ||
                                     type.manifold->TangentSize() != type.tangent_size
                               : type.tangent_size != type.ambient_size) {
    return Status::InvalidArgument("variable type '" + type.tag +
                                   "': the manifold's sizes are not ambient_size / tangent_size "
                                   "(no manifold: Euclidean, tangent_size == ambient_size)");
  }
  if (!type.identity.empty()) {
    bool finite = static_cast<int>(type.identity.size()) == type.ambient_size;
    for (double value : type.identity) finite = finite && std::isfinite(value);
    if (!finite) {
      return Status::InvalidArgument("variable type '" + type.tag +
                                     "' has an identity that is not ambient_size finite values");
    }
  }
  if (type.parse && !type.write) {
    return Status::InvalidArgument("variable type '" + type.tag +
                                   "' overrides parse but not write");
  }
  if (static_cast<bool>(type.compose) != static_cast<bool>(type.inverse)) {
    return Status::InvalidArgument("variable type '" + type.tag +
                                   "' has only one of compose and inverse");
  }
  const std::string tag = type.tag;
  variables_.emplace(tag, std::move(type));
  return Status::Ok();
}

Status FactorRegistry::MergeFrom(FactorRegistry* other) {
  for (const auto& [tag, type] : other->types_) {
    CAIRN_RETURN_IF_ERROR(CheckNewTag("factor", "variable", tag, type.name, types_, variables_));
  }
  for (const auto& [tag, type] : other->variables_) {
    CAIRN_RETURN_IF_ERROR(CheckNewTag("variable", "factor", tag, type.name, variables_, types_));
  }
  // Moves the nodes: no type is copied. This registry's relative-pose factors stay first.
  types_.merge(other->types_);
  variables_.merge(other->variables_);
  relative_pose_of_.merge(other->relative_pose_of_);
  other->relative_pose_of_.clear();
  return Status::Ok();
}

const FactorType* FactorRegistry::Find(std::string_view tag) const {
  const auto it = types_.find(tag);
  return it == types_.end() ? nullptr : &it->second;
}

const VariableType* FactorRegistry::FindVariable(std::string_view tag) const {
  const auto it = variables_.find(tag);
  return it == variables_.end() ? nullptr : &it->second;
}

const FactorType* FactorRegistry::FindRelativePoseFactor(std::string_view variable_tag) const {
  const auto it = relative_pose_of_.find(variable_tag);
  return it == relative_pose_of_.end() ? nullptr : Find(it->second);
}

std::vector<std::string> FactorRegistry::Tags() const {
  std::vector<std::string> tags;
  tags.reserve(types_.size());
  for (const auto& entry : types_) tags.push_back(entry.first);
  return tags;
}

std::vector<std::string> FactorRegistry::VariableTags() const {
  std::vector<std::string> tags;
  tags.reserve(variables_.size());
  for (const auto& entry : variables_) tags.push_back(entry.first);
  return tags;
}

Status ParseFactorFields(const FactorType& type, const std::vector<std::string_view>& fields,
                         Factor* factor) {
  const int arity = static_cast<int>(type.vertex_types.size());
  const int offset = type.carries_se3_offset ? 1 : 0;  // fields of the offset id
  const int information_size = type.error_size * (type.error_size + 1) / 2;
  const int expected = arity + offset + type.measurement_size + information_size;
  if (static_cast<int>(fields.size()) != expected) {
    const std::string ids = offset == 0  ? std::to_string(arity) + " ids, "
                            : arity == 1 ? "1 id, 1 offset id, "
                                         : std::to_string(arity) + " ids, 1 offset id, ";
    return Status::InvalidArgument("expected " + std::to_string(expected) +
                                   " fields after the tag (" + ids +
                                   std::to_string(type.measurement_size) + " measurement values, " +
                                   std::to_string(information_size) +
                                   " information entries), got " + std::to_string(fields.size()));
  }
  if (offset != 0) {
    VertexId offset_id = 0;
    CAIRN_RETURN_IF_ERROR(ParseVertexId(fields[arity], &offset_id).WithPrefix("offset id"));
    if (offset_id != 0) {
      return Status::InvalidArgument("offset id " + std::to_string(offset_id) +
                                     " is not supported: cairn has no sensor offsets and reads "
                                     "only offset 0, the identity");
    }
  }
  factor->tag = type.tag;
  factor->vertices.resize(arity);
  for (int i = 0; i < arity; ++i)
    CAIRN_RETURN_IF_ERROR(ParseVertexId(fields[i], &factor->vertices[i]));
  const int first_value = arity + offset;
  factor->measurement.resize(type.measurement_size);
  for (int i = 0; i < type.measurement_size; ++i) {
    CAIRN_RETURN_IF_ERROR(ParseFiniteDouble(fields[first_value + i], &factor->measurement[i]));
  }
  std::vector<double> upper(information_size);
  for (int i = 0; i < information_size; ++i) {
    CAIRN_RETURN_IF_ERROR(
        ParseFiniteDouble(fields[first_value + type.measurement_size + i], &upper[i]));
  }
  factor->information = UpperTriangleToSymmetric(upper.data(), type.error_size);
  return Status::Ok();
}

std::string WriteFactorFields(const FactorType& type, const Factor& factor) {
  std::string line;
  for (VertexId id : factor.vertices) {
    if (!line.empty()) line += ' ';
    line += std::to_string(id);
  }
  if (type.carries_se3_offset) line += " 0";
  for (double value : factor.measurement) line += ' ' + FormatDouble(value);
  std::vector<double> upper(type.error_size * (type.error_size + 1) / 2);
  SymmetricToUpperTriangle(factor.information, upper.data());
  for (double value : upper) line += ' ' + FormatDouble(value);
  return line;
}

Status ParseFactorLine(const FactorType& type, const std::vector<std::string_view>& fields,
                       Factor* factor) {
  if (type.parse) {
    CAIRN_RETURN_IF_ERROR(type.parse(fields, factor));
    factor->tag = type.tag;
    // A custom parser's output is checked for shape before anything indexes by it.
    if (factor->vertices.size() != type.vertex_types.size()) {
      return Status::InvalidArgument("parsed " + std::to_string(factor->vertices.size()) +
                                     " vertex ids, the type connects " +
                                     std::to_string(type.vertex_types.size()));
    }
    if (factor->information.rows() != type.error_size ||
        factor->information.cols() != type.error_size) {
      return Status::InvalidArgument("parsed information is not " +
                                     std::to_string(type.error_size) + "x" +
                                     std::to_string(type.error_size));
    }
    return Status::Ok();
  }
  return ParseFactorFields(type, fields, factor);
}

}  // namespace cairn
