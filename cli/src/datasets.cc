#include "cairn/cli/datasets.h"

#include <algorithm>
#include <filesystem>
#include <map>
#include <system_error>

#include "cairn/cli/list_flags.h"
#include "cairn/core/graph_io.h"

namespace cairn {
namespace cli {

Status FindDatasets(const std::string& dir, const std::string& names,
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
  std::vector<std::string> listed;
  for (const std::string& name : SplitList(names)) {
    if (std::find(listed.begin(), listed.end(), name) == listed.end()) listed.push_back(name);
  }
  if (listed.empty()) {
    for (const fs::path& file : files) datasets->push_back(entry(file));
    return Status::Ok();
  }
  for (const std::string& name : listed) {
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

Status ForEachDataset(const std::string& dir, const std::string& names,
                      const FactorRegistry& registry,
                      const std::function<Status(const DatasetFile&, const PoseGraph&)>& run) {
  std::vector<DatasetFile> files;
  CAIRN_RETURN_IF_ERROR(FindDatasets(dir, names, &files));
  for (const DatasetFile& file : files) {
    if (file.path.empty()) return Status::NotFound(file.name + ": no such dataset in " + dir);
    PoseGraph graph(&registry);
    Status status =
        ReadGraph(file.path, GraphFormat::kAuto, ReadOptions(), &graph, /*report=*/nullptr);
    if (status.ok()) status = run(file, graph);
    CAIRN_RETURN_IF_ERROR(status.WithPrefix(file.name));
  }
  return Status::Ok();
}

}  // namespace cli
}  // namespace cairn
