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

// Runs an executable's main body, `return cli::RunGuarded(Main, argc, argv);`, turning an
// allocation failure anywhere below it (std::bad_alloc, std::length_error: a size past what a
// container holds) into the failure exit "<program>: out of memory (...)" instead of
// std::terminate's abort. The library bounds what input can allocate (docs/tools.md, "Limits");
// this is the last line of defence, for what no bound foresaw.
int RunGuarded(int (*body)(int argc, char** argv), int argc, char** argv);

}  // namespace cli
}  // namespace cairn

#endif  // CAIRN_CLI_FAILURE_H_
