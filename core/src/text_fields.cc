#include "cairn/core/text_fields.h"

#include <charconv>
#include <cmath>

namespace cairn {

void SplitFields(std::string_view line, std::vector<std::string_view>* fields) {
  fields->clear();
  size_t i = 0;
  const auto is_space = [](char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\n'; };
  while (i < line.size()) {
    while (i < line.size() && is_space(line[i])) ++i;
    const size_t begin = i;
    while (i < line.size() && !is_space(line[i])) ++i;
    if (i > begin) fields->push_back(line.substr(begin, i - begin));
  }
}

std::vector<std::string_view> SplitFields(std::string_view line) {
  std::vector<std::string_view> fields;
  SplitFields(line, &fields);
  return fields;
}

Status ForEachDataLine(std::istream& in, const std::string& name, const DataLineVisitor& visit,
                       int* lines) {
  std::string text;
  std::vector<std::string_view> fields;
  int line = 0;
  while (std::getline(in, text)) {
    ++line;
    if (!text.empty() && text.back() == '\r') text.pop_back();
    SplitFields(text, &fields);
    if (fields.empty() || fields[0].front() == '#') continue;
    CAIRN_RETURN_IF_ERROR(visit(line, fields, text));
  }
  if (in.bad()) return Status::IoError(name + ": read failed after line " + std::to_string(line));
  if (lines != nullptr) *lines = line;
  return Status::Ok();
}

Status ParseFiniteDouble(std::string_view field, double* value) {
  std::string_view digits = field;
  if (!digits.empty() && digits.front() == '+') {
    digits.remove_prefix(1);
    if (!digits.empty() && (digits.front() == '-' || digits.front() == '+')) digits = {};  // "+-5"
  }
  const char* end = digits.data() + digits.size();
  const auto result = std::from_chars(digits.data(), end, *value);
  if (result.ec == std::errc::result_out_of_range) {
    return Status::InvalidArgument("number out of range: '" + EscapeForMessage(field) + "'");
  }
  if (result.ec != std::errc() || result.ptr != end || digits.empty()) {
    return Status::InvalidArgument("not a number: '" + EscapeForMessage(field) + "'");
  }
  if (!std::isfinite(*value)) {
    return Status::InvalidArgument("non-finite number: '" + EscapeForMessage(field) + "'");
  }
  return Status::Ok();
}

Status ParseVertexId(std::string_view field, VertexId* id) {
  const char* end = field.data() + field.size();
  const auto result = std::from_chars(field.data(), end, *id);
  if (result.ec != std::errc() || result.ptr != end || field.empty()) {
    return Status::InvalidArgument("not a vertex id: '" + EscapeForMessage(field) + "'");
  }
  return Status::Ok();
}

std::string EscapeForMessage(std::string_view text) {
  constexpr char kHex[] = "0123456789abcdef";
  std::string escaped;
  const std::string_view shown = text.substr(0, kMessageTextBytes);
  for (const char c : shown) {
    const unsigned char byte = static_cast<unsigned char>(c);
    if (byte < 0x20 || byte >= 0x7f) {
      escaped += "\\x";
      escaped += kHex[byte >> 4];
      escaped += kHex[byte & 0xf];
    } else {
      escaped += c;
    }
  }
  if (shown.size() < text.size()) escaped += "...(" + std::to_string(text.size()) + " bytes)";
  return escaped;
}

std::string FormatDouble(double value) {
  char buffer[64];
  const auto result = std::to_chars(buffer, buffer + sizeof(buffer), value);
  return std::string(buffer, result.ptr);
}

}  // namespace cairn
