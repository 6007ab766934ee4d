#ifndef CAIRN_TOOLKIT_JSON_WRITER_H_
#define CAIRN_TOOLKIT_JSON_WRITER_H_

#include <string>
#include <vector>

namespace cairn {

// A flat JSON object built field by field, for summaries and benchmark rows.
class JsonObject {
 public:
  JsonObject& Add(const std::string& key, const std::string& value);
  JsonObject& Add(const std::string& key, const char* value);
  JsonObject& Add(const std::string& key, double value);  // non-finite values become null
  JsonObject& Add(const std::string& key, int value);
  JsonObject& Add(const std::string& key, bool value);
  std::string ToString() const;  // {"key": value, ...}

 private:
  std::vector<std::pair<std::string, std::string>> fields_;  // key, encoded value
};

// `text` as a JSON string literal.
std::string JsonQuote(const std::string& text);

}  // namespace cairn

#endif  // CAIRN_TOOLKIT_JSON_WRITER_H_
