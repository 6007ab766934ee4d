#ifndef CAIRN_PYTHON_ERRORS_H_
#define CAIRN_PYTHON_ERRORS_H_

#include <pybind11/pybind11.h>

#include "cairn/core/status.h"

namespace cairn {
namespace python {

// cairn.Error and one subclass per Status code, each also deriving from the Python exception a
// user would catch for it:
//   InvalidArgument     cairn.InvalidArgumentError     (ValueError)
//   NotFound            cairn.NotFoundError            (LookupError)
//   IoError             cairn.IoError                  (OSError)
//   FailedPrecondition  cairn.FailedPreconditionError  (RuntimeError)
//   Internal            cairn.InternalError            (RuntimeError)
// cairn.Error itself derives from RuntimeError. The message is the Status message unchanged, so
// file errors read "path:line: TAG: ...".
void RegisterErrors(pybind11::module_& module);

// Raises the exception of `status`'s code (above) unless it is OK.
void ThrowIfError(const Status& status);

}  // namespace python
}  // namespace cairn

#endif  // CAIRN_PYTHON_ERRORS_H_
