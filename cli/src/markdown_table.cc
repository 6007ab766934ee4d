#include "cairn/cli/markdown_table.h"

#include <cstdio>

namespace cairn {
namespace cli {

void PrintMarkdownHeader(const std::vector<std::string>& columns) {
  std::string head = "|", rule = "|";
  for (const std::string& column : columns) {
    head += " " + column + " |";
    rule += "---|";
  }
  std::printf("%s\n%s\n", head.c_str(), rule.c_str());
}

}  // namespace cli
}  // namespace cairn
