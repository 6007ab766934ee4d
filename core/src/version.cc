#include "cairn/version.h"

namespace cairn {

const char* VersionString() { return CAIRN_VERSION; }

}  // namespace cairn
