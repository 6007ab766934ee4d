#include "cairn/core/factor_registry.h"

#include <utility>

#include "cairn/core/information.h"
#include "cairn/core/text_fields.h"

namespace cairn {

Status FactorRegistry::Register(FactorType type) {
  if (type.tag.empty()) return Status::InvalidArgument("factor type '" + type.name + "' has an empty tag");
  if (types_.count(type.tag) != 0) {
    return Status::InvalidArgument("factor tag '" + type.tag + "' is already registered (by '" +
                                   types_.at(type.tag).name + "')");
  }
  if (!type.make_cost) return Status::InvalidArgument("factor type '" + type.tag + "' has no make_cost");
  if (type.vertex_kinds.empty()) {
    return Status::InvalidArgument("factor type '" + type.tag + "' connects no vertex");
  }
  if (type.error_size <= 0 || type.error_size > kMaxFactorErrorSize || type.measurement_size < 0 ||
      type.measurement_size > kMaxFactorMeasurementSize ||
      type.vertex_kinds.size() > static_cast<size_t>(kMaxFactorVertices)) {
    return Status::InvalidArgument("factor type '" + type.tag + "' has invalid sizes (error_size 1.." +
                                   std::to_string(kMaxFactorErrorSize) + ", measurement_size 0.." +
                                   std::to_string(kMaxFactorMeasurementSize) + ", at most " +
                                   std::to_string(kMaxFactorVertices) + " vertices)");
  }
  // The g2o reader must be able to tell the tag apart from its own keywords and comments.
  if (type.tag.find_first_of(" \t\r\n") != std::string::npos || type.tag.front() == '#' ||
      type.tag == "VERTEX_SE2" || type.tag == "VERTEX_SE3:QUAT" || type.tag == "FIX" ||
      type.tag == "PARAMS_SE3OFFSET") {
    return Status::InvalidArgument("factor tag '" + type.tag +
                                   "' is reserved or not a single word (no '#' start)");
  }
  if (type.position_only && (!type.is_absolute || type.vertex_kinds.size() != 1)) {
    return Status::InvalidArgument("factor type '" + type.tag +
                                   "' is position_only but not a unary absolute factor");
  }
  if (type.predict_absolute && (!type.is_absolute || type.vertex_kinds.size() != 1)) {
    return Status::InvalidArgument("factor type '" + type.tag +
                                   "' has predict_absolute but is not a unary absolute factor");
  }
  if (type.parse && !type.write) {
    return Status::InvalidArgument("factor type '" + type.tag + "' overrides parse but not write");
  }
  const std::string tag = type.tag;
  types_.emplace(tag, std::move(type));
  return Status::Ok();
}

Status FactorRegistry::MergeFrom(FactorRegistry* other) {
  for (const auto& entry : other->types_) {
    const auto it = types_.find(entry.first);
    if (it != types_.end()) {
      return Status::InvalidArgument("factor tag '" + entry.first + "' is already registered (by '" +
                                     it->second.name + "')");
    }
  }
  types_.merge(other->types_);  // moves the nodes: no FactorType is copied
  return Status::Ok();
}

const FactorType* FactorRegistry::Find(std::string_view tag) const {
  const auto it = types_.find(tag);
  return it == types_.end() ? nullptr : &it->second;
}

std::vector<std::string> FactorRegistry::Tags() const {
  std::vector<std::string> tags;
  tags.reserve(types_.size());
  for (const auto& entry : types_) tags.push_back(entry.first);
  return tags;
}

Status ParseFactorFields(const FactorType& type, const std::vector<std::string_view>& fields,
                         Factor* factor) {
  const int arity = static_cast<int>(type.vertex_kinds.size());
  const int information_size = type.error_size * (type.error_size + 1) / 2;
  const int expected = arity + type.measurement_size + information_size;
  if (static_cast<int>(fields.size()) != expected) {
    return Status::InvalidArgument("expected " + std::to_string(expected) + " fields after the tag (" +
                                   std::to_string(arity) + " ids, " +
                                   std::to_string(type.measurement_size) + " measurement values, " +
                                   std::to_string(information_size) +
                                   " information entries), got " + std::to_string(fields.size()));
  }
  factor->tag = type.tag;
  factor->vertices.resize(arity);
  for (int i = 0; i < arity; ++i) CAIRN_RETURN_IF_ERROR(ParseVertexId(fields[i], &factor->vertices[i]));
  factor->measurement.resize(type.measurement_size);
  for (int i = 0; i < type.measurement_size; ++i) {
    CAIRN_RETURN_IF_ERROR(ParseFiniteDouble(fields[arity + i], &factor->measurement[i]));
  }
  std::vector<double> upper(information_size);
  for (int i = 0; i < information_size; ++i) {
    CAIRN_RETURN_IF_ERROR(ParseFiniteDouble(fields[arity + type.measurement_size + i], &upper[i]));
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
    if (factor->vertices.size() != type.vertex_kinds.size()) {
      return Status::InvalidArgument("parsed " + std::to_string(factor->vertices.size()) +
                                     " vertex ids, the type connects " +
                                     std::to_string(type.vertex_kinds.size()));
    }
    if (factor->information.rows() != type.error_size || factor->information.cols() != type.error_size) {
      return Status::InvalidArgument("parsed information is not " + std::to_string(type.error_size) +
                                     "x" + std::to_string(type.error_size));
    }
    return Status::Ok();
  }
  return ParseFactorFields(type, fields, factor);
}

}  // namespace cairn
