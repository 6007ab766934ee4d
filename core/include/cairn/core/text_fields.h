#ifndef CAIRN_CORE_TEXT_FIELDS_H_
#define CAIRN_CORE_TEXT_FIELDS_H_

#include <string>
#include <string_view>
#include <vector>

#include "cairn/core/status.h"
#include "cairn/core/vertex.h"

namespace cairn {

// Helpers for parsing and writing whitespace-separated file lines; public so that a custom
// factor's parse/write can use them.

// Splits on spaces, tabs and CR; views point into `line`.
std::vector<std::string_view> SplitFields(std::string_view line);

// A finite double (NaN and inf are rejected with a message naming the field).
Status ParseFiniteDouble(std::string_view field, double* value);
// A vertex id: a decimal integer.
Status ParseVertexId(std::string_view field, VertexId* id);

// Shortest text that reads back to exactly `value`.
std::string FormatDouble(double value);

}  // namespace cairn

#endif  // CAIRN_CORE_TEXT_FIELDS_H_
