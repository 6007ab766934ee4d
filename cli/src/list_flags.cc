#include "cairn/cli/list_flags.h"

#include <cerrno>
#include <cstdlib>
#include <sstream>

namespace cairn {
namespace cli {
namespace {

// strtod / strtoll over the whole item, with errno for out-of-range values.
bool Parse(const std::string& item, double* value) {
  char* end = nullptr;
  errno = 0;
  *value = std::strtod(item.c_str(), &end);
  return errno == 0 && *end == '\0';
}

bool Parse(const std::string& item, int64_t* value) {
  char* end = nullptr;
  errno = 0;
  *value = std::strtoll(item.c_str(), &end, 10);
  return errno == 0 && *end == '\0';
}

template <typename T>
Status ParseList(const std::string& flag, const std::string& list, const char* what,
                 std::vector<T>* values) {
  values->clear();
  for (const std::string& item : SplitList(list)) {
    T value;
    if (!Parse(item, &value)) {
      return Status::InvalidArgument("--" + flag + ": '" + item + "' is not " + what);
    }
    values->push_back(value);
  }
  return Status::Ok();
}

}  // namespace

std::vector<std::string> SplitList(const std::string& list) {
  std::vector<std::string> items;
  std::stringstream stream(list);
  for (std::string item; std::getline(stream, item, ',');) {
    const size_t begin = item.find_first_not_of(" \t");
    if (begin == std::string::npos) continue;
    items.push_back(item.substr(begin, item.find_last_not_of(" \t") - begin + 1));
  }
  return items;
}

Status ParseNumberList(const std::string& flag, const std::string& list,
                       std::vector<double>* values) {
  return ParseList(flag, list, "a number", values);
}

Status ParseIntegerList(const std::string& flag, const std::string& list,
                        std::vector<int64_t>* values) {
  return ParseList(flag, list, "an integer", values);
}

}  // namespace cli
}  // namespace cairn
