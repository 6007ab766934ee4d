#ifndef CAIRN_PYTHON_FIELDS_H_
#define CAIRN_PYTHON_FIELDS_H_

#include <type_traits>

// nlohmann-json's NLOHMANN_JSON_PASTE (up to 64 arguments), the same expansion as
// CAIRN_CLI_JSON_OF's (cairn/cli/json_output.h).
#include <nlohmann/json.hpp>

// Struct fields bound to Python attributes of the same name, each name written once:
//   CAIRN_PY_READONLY(summary, vertices, factors);
// is summary.def_readonly("vertices", &SolveSummary::vertices); and the same for factors, in the
// order given, where `summary` is a pybind11::class_<SolveSummary> (CAIRN_PY_READWRITE:
// def_readwrite). A field with a docstring is bound by itself with def_readonly/def_readwrite.
#define CAIRN_PY_READONLY(cls, ...) CAIRN_PY_BIND_FIELDS(cls, CAIRN_PY_DEF_READONLY, __VA_ARGS__)
#define CAIRN_PY_READWRITE(cls, ...) CAIRN_PY_BIND_FIELDS(cls, CAIRN_PY_DEF_READWRITE, __VA_ARGS__)

#define CAIRN_PY_BIND_FIELDS(cls, bind, ...)                                     \
  [](auto& cairn_py_class) {                                                     \
    using CairnPyStruct = typename std::decay_t<decltype(cairn_py_class)>::type; \
    NLOHMANN_JSON_EXPAND(NLOHMANN_JSON_PASTE(bind, __VA_ARGS__))                 \
  }(cls)
#define CAIRN_PY_DEF_READONLY(field) cairn_py_class.def_readonly(#field, &CairnPyStruct::field);
#define CAIRN_PY_DEF_READWRITE(field) cairn_py_class.def_readwrite(#field, &CairnPyStruct::field);

#endif  // CAIRN_PYTHON_FIELDS_H_
