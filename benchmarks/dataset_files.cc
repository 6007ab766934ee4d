#include "benchmarks/dataset_files.h"

#include <algorithm>
#include <filesystem>
#include <map>
#include <sstream>
#include <system_error>

namespace cairn {
namespace internal {

std::vector<std::string> SplitDatasetNames(const std::string& list) {
  std::vector<std::string> names;
  std::stringstream stream(list);
  std::string name;
  while (std::getline(stream, name, ',')) {
    const size_t begin = name.find_first_not_of(" \t");
    if (begin == std::string::npos) continue;
    name = name.substr(begin, name.find_last_not_of(" \t") - begin + 1);
    if (std::find(names.begin(), names.end(), name) == names.end()) names.push_back(name);
  }
  return names;
}

Status FindDatasets(const std::string& dir, const std::vector<std::string>& names,
                    std::vector<DatasetFile>* datasets) {
  namespace fs = std::filesystem;
  std::error_code error;
  if (!fs::is_directory(dir, error)) return Status::NotFound(dir + ": not a directory");
  std::vector<fs::path> files;
  for (fs::directory_iterator it(dir, error), end; !error && it != end; it.increment(error)) {
    const fs::path& path = it->path();
    const bool regular = it->is_regular_file(error);
    if (regular && (path.extension() == ".g2o" || path.extension() == ".graph"))
      files.push_back(path);
  }
  if (error) return Status::IoError(dir + ": " + error.message());
  std::sort(files.begin(), files.end());

  std::map<std::string, int> stem_count;
  for (const fs::path& file : files) ++stem_count[file.stem().string()];
  auto entry = [&](const fs::path& file) {
    const std::string stem = file.stem().string();
    return DatasetFile{stem_count[stem] > 1 ? file.filename().string() : stem, file.string()};
  };

  datasets->clear();
  if (names.empty()) {
    for (const fs::path& file : files) datasets->push_back(entry(file));
    return Status::Ok();
  }
  for (const std::string& name : names) {
    const size_t before = datasets->size();
    for (const fs::path& file : files) {
      if (file.stem().string() == name || file.filename().string() == name) {
        datasets->push_back(entry(file));
      }
    }
    if (datasets->size() == before) datasets->push_back(DatasetFile{name, ""});
  }
  return Status::Ok();
}

}  // namespace internal
}  // namespace cairn
