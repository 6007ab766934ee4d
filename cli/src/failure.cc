#include "cairn/cli/failure.h"

#include <cstdio>
#include <cstdlib>
#include <new>
#include <stdexcept>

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

int RunGuarded(int (*body)(int argc, char** argv), int argc, char** argv) {
  try {
    return body(argc, argv);
  } catch (const std::bad_alloc& error) {
    return Fail(std::string("out of memory (") + error.what() +
                "): the input needs more memory than this process can get");
  } catch (const std::length_error& error) {
    return Fail(std::string("out of memory (std::length_error: ") + error.what() +
                "): the input asks for a size no container can hold");
  }
}

}  // namespace cli
}  // namespace cairn
