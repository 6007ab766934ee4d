#ifndef CAIRN_CLI_STARTUP_H_
#define CAIRN_CLI_STARTUP_H_

#include <string>
#include <vector>

namespace cairn {
namespace cli {

// Whether Start makes CHOLMOD's OpenMP team serial first (openmp_serial.h): for the executables
// that solve.
enum class OpenMp { kLimitThreads, kAsIs };

// The first line of an executable's main(): keeps freed memory for reuse (malloc_tuning.h),
// with OpenMp::kLimitThreads makes OpenMP serial unless OMP_THREAD_LIMIT is set, then parses the
// gflags (removing them from argc/argv; --help, --helpfull and --version print and exit 0,
// help.h, --help shows `usage`) and starts glog, logging to stderr.
// `required_flags` are string flags (names without the dashes) that must be set: for an empty one
// Start exits through Fail (failure.h) with "--<flag> is required".
void Start(const char* usage, int* argc, char*** argv, OpenMp openmp = OpenMp::kLimitThreads,
           const std::vector<std::string>& required_flags = {});

}  // namespace cli
}  // namespace cairn

#endif  // CAIRN_CLI_STARTUP_H_
