#ifndef CAIRN_CLI_HELP_H_
#define CAIRN_CLI_HELP_H_

#include <string>
#include <vector>

#include <gflags/gflags.h>

namespace cairn {
namespace cli {

// --help, --helpshort, --helpfull and --version of every executable, handled by Start
// (startup.h) after gflags has parsed the flags without acting on its help flags.

// The program's own flags, sorted by name: those defined in the object that holds this code (the
// executable, with the static cairn_cli in it). gflags' and glog's flags live in their shared
// libraries and are left out.
std::vector<gflags::CommandLineFlagInfo> OwnFlags();

// --help (and --helpshort): "<program>: <usage>", then OwnFlags without source file names, then
// the help flags; ends with a newline.
std::string HelpText(const std::string& program, const std::string& usage);

// --version: "<program> <CAIRN_VERSION>" and a newline.
std::string VersionText(const std::string& program);

// Prints HelpText, VersionText or (--helpfull) every flag gflags knows on stdout and exits 0 when
// one of those flags is set; hands gflags' other help flags (--helpxml, --helpon, --helpmatch,
// --helppackage) to gflags, which exits. Returns when none is set.
void HandleHelpAndVersionFlags(const std::string& program, const std::string& usage);

}  // namespace cli
}  // namespace cairn

#endif  // CAIRN_CLI_HELP_H_
