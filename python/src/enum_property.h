#ifndef CAIRN_PYTHON_ENUM_PROPERTY_H_
#define CAIRN_PYTHON_ENUM_PROPERTY_H_

#include <string>
#include <utility>
#include <vector>

#include <pybind11/pybind11.h>

#include "cairn/core/status.h"
#include "errors.h"

namespace cairn {
namespace python {

// Options whose C++ type is an enum appear in Python as the names the command-line flags take
// ("lm", "suitesparse", "chordal"), converted by cairn's own Parse*/ *Name functions, so a wrong
// name raises InvalidArgumentError with the list of valid ones.
template <typename Class, typename Enum>
void DefEnumProperty(pybind11::class_<Class>& cls, const char* name, Enum Class::*member,
                     Status (*parse)(const std::string&, Enum*), const char* (*to_name)(Enum),
                     const char* doc) {
  cls.def_property(
      name, [member, to_name](const Class& self) { return std::string(to_name(self.*member)); },
      [member, parse, name](Class& self, const std::string& value) {
        Enum parsed;
        ThrowIfError(parse(value, &parsed).WithPrefix(name));
        self.*member = parsed;
      },
      doc);
}

// The same for enums without Parse/Name functions: `names` lists every value with its name.
template <typename Class, typename Enum>
void DefEnumProperty(pybind11::class_<Class>& cls, const char* name, Enum Class::*member,
                     std::vector<std::pair<Enum, std::string>> names, const char* doc) {
  cls.def_property(
      name,
      [member, names](const Class& self) {
        for (const auto& [value, value_name] : names) {
          if (value == self.*member) return value_name;
        }
        return std::string("unknown");
      },
      [member, names, name](Class& self, const std::string& value) {
        std::string valid;
        for (const auto& [enum_value, value_name] : names) {
          if (value_name == value) {
            self.*member = enum_value;
            return;
          }
          valid += (valid.empty() ? "" : ", ") + value_name;
        }
        ThrowIfError(Status::InvalidArgument(std::string(name) + ": unknown value '" + value +
                                             "' (expected " + valid + ")"));
      },
      doc);
}

// Constructs T with keyword arguments setting its Python attributes: Options(max_iterations=5).
// Raises TypeError for a name T has no attribute for.
template <typename T>
T FromKeywords(const pybind11::kwargs& keywords) {
  T value;
  pybind11::object view = pybind11::cast(&value, pybind11::return_value_policy::reference);
  for (const auto& item : keywords) {
    const std::string key = pybind11::str(item.first);
    if (!pybind11::hasattr(view, key.c_str())) {
      throw pybind11::type_error("unexpected keyword argument '" + key + "'");
    }
    pybind11::setattr(view, item.first, item.second);
  }
  return value;
}

}  // namespace python
}  // namespace cairn

#endif  // CAIRN_PYTHON_ENUM_PROPERTY_H_
