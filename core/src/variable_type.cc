#include "cairn/core/variable_type.h"

#include <cmath>
#include <string>
#include <utility>

#include "cairn/core/text_fields.h"

namespace cairn {

VariableType EuclideanVariableType(std::string name, std::string tag, int dimension) {
  VariableType type;
  type.name = std::move(name);
  type.tag = std::move(tag);
  type.ambient_size = dimension;
  type.tangent_size = dimension;
  return type;
}

Status NormalizeEstimate(const VariableType& type, double* estimate) {
  for (int i = 0; i < type.ambient_size; ++i) {
    if (!std::isfinite(estimate[i]))
      return Status::InvalidArgument("vertex estimate is not finite");
  }
  return type.normalize ? type.normalize(estimate) : Status::Ok();
}

Status ParseVariableFields(const VariableType& type, const std::vector<std::string_view>& fields,
                           double* estimate) {
  if (static_cast<int>(fields.size()) != type.ambient_size) {
    return Status::InvalidArgument("expected " + std::to_string(type.ambient_size) +
                                   " values after the id, got " + std::to_string(fields.size()));
  }
  for (int i = 0; i < type.ambient_size; ++i) {
    CAIRN_RETURN_IF_ERROR(ParseFiniteDouble(fields[i], &estimate[i]));
  }
  return Status::Ok();
}

std::string WriteVariableFields(const VariableType& type, const double* estimate) {
  std::string text;
  for (int i = 0; i < type.ambient_size; ++i) {
    if (i > 0) text += ' ';
    text += FormatDouble(estimate[i]);
  }
  return text;
}

}  // namespace cairn
