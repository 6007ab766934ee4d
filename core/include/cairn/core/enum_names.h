#ifndef CAIRN_CORE_ENUM_NAMES_H_
#define CAIRN_CORE_ENUM_NAMES_H_

#include <cstddef>
#include <string>

#include "cairn/core/status.h"

// The names of an option's values (in flags, JSON, messages) in one table per enum, read by
// both its Parse...() and its ...Name() (CAIRN_ENUM_NAME_FUNCTIONS below defines the two):
//
//   constexpr internal::EnumName<GraphFormat> kGraphFormatNames[] = {
//       {GraphFormat::kAuto, "auto"}, {GraphFormat::kG2o, "g2o"}, {GraphFormat::kToro, "toro"}};
namespace cairn::internal {

template <typename Enum>
struct EnumName {
  Enum value;
  const char* name;
};

// The value named `name` in `names`; otherwise InvalidArgument "unknown <what> '<name>' (a, b,
// ...)" listing the names in table order, and `*value` left as it was.
template <typename Enum, size_t N>
Status ParseEnumName(const std::string& name, const EnumName<Enum> (&names)[N], const char* what,
                     Enum* value) {
  for (const EnumName<Enum>& entry : names) {
    if (name == entry.name) {
      *value = entry.value;
      return Status::Ok();
    }
  }
  std::string known;
  for (const EnumName<Enum>& entry : names) {
    known += (known.empty() ? "" : ", ") + std::string(entry.name);
  }
  return Status::InvalidArgument("unknown " + std::string(what) + " '" + name + "' (" + known +
                                 ")");
}

// The name of `value` in `names`, or `unknown` for a value the table does not hold.
template <typename Enum, size_t N>
const char* EnumNameOf(Enum value, const EnumName<Enum> (&names)[N],
                       const char* unknown = "unknown") {
  for (const EnumName<Enum>& entry : names) {
    if (entry.value == value) return entry.name;
  }
  return unknown;
}

}  // namespace cairn::internal

// Defines an enum's public pair `Status parse(const std::string& name, Enum* value)` and
// `const char* to_name(Enum value)` from its table, at namespace cairn scope:
//   CAIRN_ENUM_NAME_FUNCTIONS(World, kWorldNames, "world", ParseWorld, WorldName)
#define CAIRN_ENUM_NAME_FUNCTIONS(Enum, table, what, parse, to_name)   \
  Status parse(const std::string& name, Enum* value) {                 \
    return ::cairn::internal::ParseEnumName(name, table, what, value); \
  }                                                                    \
  const char* to_name(Enum value) { return ::cairn::internal::EnumNameOf(value, table); }

#endif  // CAIRN_CORE_ENUM_NAMES_H_
