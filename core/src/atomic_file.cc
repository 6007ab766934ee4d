#include "cairn/core/atomic_file.h"

#include <cstdio>
#include <fstream>
#include <unistd.h>

namespace cairn {

Status WriteFileAtomically(const std::string& path, const std::string& content) {
  const std::string temporary = path + ".tmp." + std::to_string(::getpid());
  {
    std::ofstream out(temporary);
    if (!out) return Status::IoError(path + ": cannot open " + temporary + " for writing");
    out << content;
    out.flush();
    if (!out) {
      std::remove(temporary.c_str());
      return Status::IoError(path + ": write failed");
    }
  }
  if (std::rename(temporary.c_str(), path.c_str()) != 0) {
    std::remove(temporary.c_str());
    return Status::IoError(path + ": cannot rename " + temporary + " into place");
  }
  return Status::Ok();
}

}  // namespace cairn
