#include "cairn/cli/failure.h"

#include <cstdio>
#include <cstdlib>

#include <gflags/gflags.h>

namespace cairn {
namespace cli {

int Fail(const std::string& message) {
  std::fprintf(stderr, "%s: %s\n", gflags::ProgramInvocationShortName(), message.c_str());
  return kFailureExitCode;
}

int Fail(const Status& status) { return Fail(status.message()); }

void ExitIfError(const Status& status) {
  if (!status.ok()) std::exit(Fail(status));
}

}  // namespace cli
}  // namespace cairn
