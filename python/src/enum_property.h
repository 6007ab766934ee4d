#ifndef CAIRN_PYTHON_ENUM_PROPERTY_H_
#define CAIRN_PYTHON_ENUM_PROPERTY_H_

#include <cstddef>
#include <string>
#include <utility>
#include <vector>

#include <pybind11/pybind11.h>

#include "cairn/core/status.h"
#include "errors.h"

namespace cairn {
namespace python {

// Options whose C++ type is an enum appear in Python as the names the command-line flags take
// ("lm", "suitesparse", "chordal"), so a wrong name raises InvalidArgumentError with the list of
// valid ones.

// Every value of an enum with its name.
template <typename Enum>
using EnumNames = std::vector<std::pair<Enum, std::string>>;

// The names of `values` by cairn's *Name function.
template <typename Enum, size_t kCount>
EnumNames<Enum> NamesOf(const Enum (&values)[kCount], const char* (*to_name)(Enum)) {
  EnumNames<Enum> names;
  for (Enum value : values) names.emplace_back(value, to_name(value));
  return names;
}

// The value named `name`; InvalidArgumentError "what: unknown value 'x' (expected a, b)".
template <typename Enum>
Enum ParseEnumName(const char* what, const std::string& name, const EnumNames<Enum>& names) {
  std::string valid;
  for (const auto& [value, value_name] : names) {
    if (value_name == name) return value;
    valid += (valid.empty() ? "" : ", ") + value_name;
  }
  ThrowIfError(Status::InvalidArgument(std::string(what) + ": unknown value '" + name +
                                       "' (expected " + valid + ")"));
  return names.front().first;
}

// A property converted by cairn's own Parse*/ *Name functions.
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
                     EnumNames<Enum> names, const char* doc) {
  cls.def_property(
      name,
      [member, names](const Class& self) {
        for (const auto& [value, value_name] : names) {
          if (value == self.*member) return value_name;
        }
        return std::string("unknown");
      },
      [member, names, name](Class& self, const std::string& value) {
        self.*member = ParseEnumName(name, value, names);
      },
      doc);
}

// Constructs T with keyword arguments setting its Python properties: Options(max_iterations=5).
// Raises TypeError for a name that is not a settable property of T (a method, a typo).
template <typename T>
T FromKeywords(const pybind11::kwargs& keywords) {
  T value;
  pybind11::object view = pybind11::cast(&value, pybind11::return_value_policy::reference);
  const pybind11::object type = pybind11::type::of(view);
  const pybind11::object property = pybind11::module_::import("builtins").attr("property");
  for (const auto& item : keywords) {
    const std::string key = pybind11::str(item.first);
    const pybind11::object attribute = pybind11::getattr(type, key.c_str(), pybind11::none());
    if (!pybind11::isinstance(attribute, property) || attribute.attr("fset").is_none()) {
      throw pybind11::type_error("unexpected keyword argument '" + key + "'");
    }
    pybind11::setattr(view, item.first, item.second);
  }
  return value;
}

// The Python class of the options struct T, constructed with keyword arguments (FromKeywords).
template <typename T>
pybind11::class_<T> OptionsClass(pybind11::handle scope, const char* name, const char* doc) {
  pybind11::class_<T> options(scope, name, doc);
  options.def(
      pybind11::init([](const pybind11::kwargs& keywords) { return FromKeywords<T>(keywords); }));
  return options;
}

// options.validate(): raises InvalidArgumentError where T::Validate finds a field out of range.
template <typename T>
void DefValidate(pybind11::class_<T>& options, const char* doc) {
  options.def(
      "validate", [](const T& self) { ThrowIfError(self.Validate()); }, doc);
}

}  // namespace python
}  // namespace cairn

#endif  // CAIRN_PYTHON_ENUM_PROPERTY_H_
