#ifndef CAIRN_CLI_FAILURE_H_
#define CAIRN_CLI_FAILURE_H_

#include <string>

#include "cairn/core/status.h"

namespace cairn {
namespace cli {

// An executable's failure: "<program>: <message>" on stderr and exit code 1, <program> being
// the base name of argv[0] as Start (startup.h) parsed it.
constexpr int kFailureExitCode = 1;
// A solve that stopped without converging (cairn_optimize without --allow_no_convergence): its
// outputs are written, holding the best estimate reached. 2 is left to gflags' usage errors.
constexpr int kNoConvergenceExitCode = 3;

// Prints the message and returns kFailureExitCode, for `return cli::Fail(...);` in main().
int Fail(const std::string& message);
int Fail(const Status& status);

// Does nothing for an ok `status`; otherwise prints it and exits (std::exit(kFailureExitCode)).
void ExitIfError(const Status& status);

}  // namespace cli
}  // namespace cairn

#endif  // CAIRN_CLI_FAILURE_H_
