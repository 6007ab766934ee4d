#include "cairn/cli/help.h"

#include <dlfcn.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>

#include "cairn/version.h"

namespace cairn {
namespace cli {
namespace {

// The load address of the object (executable or shared library) that holds `address`.
const void* ObjectBase(const void* address) {
  Dl_info info;
  return dladdr(address, &info) != 0 ? info.dli_fbase : nullptr;
}

bool FlagIsSet(const char* name) {
  std::string value;
  return gflags::GetCommandLineOption(name, &value) && value == "true";
}

}  // namespace

std::vector<gflags::CommandLineFlagInfo> OwnFlags() {
  const void* own = ObjectBase(reinterpret_cast<const void*>(&OwnFlags));
  std::vector<gflags::CommandLineFlagInfo> all;
  gflags::GetAllFlags(&all);  // sorted by file, then name
  std::vector<gflags::CommandLineFlagInfo> flags;
  for (const gflags::CommandLineFlagInfo& flag : all) {
    if (own != nullptr && ObjectBase(flag.flag_ptr) == own) flags.push_back(flag);
  }
  std::sort(flags.begin(), flags.end(),
            [](const auto& a, const auto& b) { return a.name < b.name; });
  return flags;
}

std::string HelpText(const std::string& program, const std::string& usage) {
  std::string text = program + ": " + usage + "\n\nFlags:\n";
  // DescribeOneFlag: "    -name (help) type: T default: D", wrapped; no file name.
  for (const gflags::CommandLineFlagInfo& flag : OwnFlags()) text += gflags::DescribeOneFlag(flag);
  return text +
         "\n    -help (this text) -helpfull (every flag, also glog's and gflags') -version (\"" +
         program + " " + CAIRN_VERSION + "\")\n";
}

std::string VersionText(const std::string& program) { return program + " " + CAIRN_VERSION + "\n"; }

void HandleHelpAndVersionFlags(const std::string& program, const std::string& usage) {
  if (FlagIsSet("version")) {
    std::fputs(VersionText(program).c_str(), stdout);
    std::exit(0);
  }
  if (FlagIsSet("help") || FlagIsSet("helpshort")) {
    std::fputs(HelpText(program, usage).c_str(), stdout);
    std::exit(0);
  }
  if (FlagIsSet("helpfull")) {
    gflags::ShowUsageWithFlagsRestrict(program.c_str(), "");
    std::exit(0);
  }
  gflags::HandleCommandLineHelpFlags();  // exits for gflags' other help flags
}

}  // namespace cli
}  // namespace cairn
