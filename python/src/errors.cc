#include "errors.h"

#include <array>

namespace cairn {
namespace python {
namespace {

namespace py = pybind11;

// Owned by the module (added to it as attributes), alive as long as the interpreter.
PyObject* base_error = nullptr;
std::array<PyObject*, 6> error_of_code{};  // indexed by Status::Code

PyObject* NewError(py::module_& module, const char* name, const char* doc, PyObject* bases) {
  const std::string qualified = std::string("cairn.") + name;
  PyObject* type = PyErr_NewExceptionWithDoc(qualified.c_str(), doc, bases, nullptr);
  if (type == nullptr) throw py::error_already_set();
  module.add_object(name, py::handle(type));
  return type;
}

PyObject* NewSubError(py::module_& module, const char* name, const char* doc, PyObject* builtin) {
  py::tuple bases = py::make_tuple(py::handle(base_error), py::handle(builtin));
  return NewError(module, name, doc, bases.ptr());
}

}  // namespace

void RegisterErrors(py::module_& module) {
  base_error = NewError(module, "Error",
                        "Base of every error cairn raises: bad input, a failed solve, a file "
                        "that cannot be read or written. The message names file and line for "
                        "file input (\"path:line: TAG: ...\").",
                        PyExc_RuntimeError);
  using Code = Status::Code;
  error_of_code[static_cast<int>(Code::kInvalidArgument)] =
      NewSubError(module, "InvalidArgumentError",
                  "Malformed input: a file line, a value, an option.", PyExc_ValueError);
  error_of_code[static_cast<int>(Code::kNotFound)] = NewSubError(
      module, "NotFoundError", "An unknown vertex id, factor key or name.", PyExc_LookupError);
  error_of_code[static_cast<int>(Code::kIoError)] =
      NewSubError(module, "IoError", "A file that cannot be read or written.", PyExc_OSError);
  error_of_code[static_cast<int>(Code::kFailedPrecondition)] = NewSubError(
      module, "FailedPreconditionError",
      "Valid input the operation cannot take: a singular system, a graph of the wrong kind.",
      PyExc_RuntimeError);
  error_of_code[static_cast<int>(Code::kInternal)] =
      NewSubError(module, "InternalError", "A solver failure (e.g. a numerical breakdown).",
                  PyExc_RuntimeError);
}

void ThrowIfError(const Status& status) {
  if (status.ok()) return;
  PyObject* type = error_of_code[static_cast<int>(status.code())];
  PyErr_SetString(type != nullptr ? type : base_error, status.message().c_str());
  throw py::error_already_set();
}

}  // namespace python
}  // namespace cairn
