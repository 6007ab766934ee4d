#ifndef CAIRN_CORE_TEXT_FIELDS_H_
#define CAIRN_CORE_TEXT_FIELDS_H_

#include <functional>
#include <istream>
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
// The same into *fields (cleared first), whose storage a line loop reuses.
void SplitFields(std::string_view line, std::vector<std::string_view>* fields);

// The line loop of a text file reader: calls `visit(line, fields, text)` for each line of `in`
// that has fields and does not start with '#' (a comment), with its number (from 1), its
// SplitFields and its text (without a trailing CR). Returns visit's first error; IoError
// "<name>: read failed after line N" if the stream breaks; else OK with the number of lines read
// in `*lines` (if not null).
using DataLineVisitor = std::function<Status(int line, const std::vector<std::string_view>& fields,
                                             const std::string& text)>;
Status ForEachDataLine(std::istream& in, const std::string& name, const DataLineVisitor& visit,
                       int* lines = nullptr);

// A finite double (NaN and inf are rejected with a message naming the field).
Status ParseFiniteDouble(std::string_view field, double* value);
// A vertex id: a decimal integer.
Status ParseVertexId(std::string_view field, VertexId* id);

// Text from a file (a field, a tag) made safe for a message: bytes below 0x20, 0x7f and above
// are written as \xNN (no terminal escapes reach stderr), and past kMessageTextBytes bytes it is
// cut with "...(N bytes)" (a 50 MB field is not copied into a message).
constexpr size_t kMessageTextBytes = 64;
std::string EscapeForMessage(std::string_view text);

// Shortest text that reads back to exactly `value`.
std::string FormatDouble(double value);

}  // namespace cairn

#endif  // CAIRN_CORE_TEXT_FIELDS_H_
