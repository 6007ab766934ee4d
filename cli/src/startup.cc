#include "cairn/cli/startup.h"

#include <cstdlib>

#include <gflags/gflags.h>
#include <glog/logging.h>

#include "cairn/cli/failure.h"
#include "cairn/cli/help.h"
#include "cairn/cli/malloc_tuning.h"
#include "cairn/cli/openmp_serial.h"
#include "cairn/version.h"

namespace cairn {
namespace cli {

void Start(const char* usage, int* argc, char*** argv, OpenMp openmp,
           const std::vector<std::string>& required_flags) {
  KeepFreedMemoryForReuse();
  if (openmp == OpenMp::kLimitThreads) MakeOpenMpSerialUnlessLimited();
  gflags::SetUsageMessage(usage);
  gflags::SetVersionString(CAIRN_VERSION);
  // gflags' own --help would list glog's flags first, with source paths, and exit 1.
  gflags::ParseCommandLineNonHelpFlags(argc, argv, /*remove_flags=*/true);
  HandleHelpAndVersionFlags(gflags::ProgramInvocationShortName(), usage);
  google::InitGoogleLogging((*argv)[0]);
  FLAGS_logtostderr = true;
  for (const std::string& flag : required_flags) {
    std::string value;
    CHECK(gflags::GetCommandLineOption(flag.c_str(), &value)) << "no flag --" << flag;
    if (value.empty()) std::exit(Fail("--" + flag + " is required"));
  }
}

}  // namespace cli
}  // namespace cairn
