#ifndef CAIRN_CLI_MARKDOWN_TABLE_H_
#define CAIRN_CLI_MARKDOWN_TABLE_H_

#include <string>
#include <vector>

namespace cairn {
namespace cli {

// Prints the head of a Markdown table to stdout, "| a | b |" and the rule "|---|---|" under it;
// the rows are the caller's printf lines.
void PrintMarkdownHeader(const std::vector<std::string>& columns);

}  // namespace cli
}  // namespace cairn

#endif  // CAIRN_CLI_MARKDOWN_TABLE_H_
