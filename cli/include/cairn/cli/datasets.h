#ifndef CAIRN_CLI_DATASETS_H_
#define CAIRN_CLI_DATASETS_H_

#include <functional>
#include <string>
#include <vector>

#include "cairn/core/factor_registry.h"
#include "cairn/core/pose_graph.h"
#include "cairn/core/status.h"

namespace cairn {
namespace cli {

// The pose-graph files of a data directory (--data_dir), chosen by a --datasets flag.
struct DatasetFile {
  std::string name;  // base name without extension ("sphere2500"); the file name if two share it
  std::string path;  // empty: a requested name with no file in the directory
};

// The graph files (.g2o, .graph) in `dir`, sorted by file name. With `names` (comma-separated,
// SplitList) non-empty, only the files whose base name (or file name) is listed, in the order
// listed, a name listed twice once; a listed name without a file gives an entry with an empty
// path. Fails only when `dir` is not a readable directory.
Status FindDatasets(const std::string& dir, const std::string& names,
                    std::vector<DatasetFile>* datasets);

// The benchmarks' dataset loop: FindDatasets, then each file read (format from the extension,
// default ReadOptions) into a graph over `registry` and handed to `run`, in order. Stops at the
// first failure: `dir` not a directory, a name without a file ("NAME: no such dataset in DIR"),
// or a file that does not read or whose `run` fails (prefixed with the dataset's name).
Status ForEachDataset(const std::string& dir, const std::string& names,
                      const FactorRegistry& registry,
                      const std::function<Status(const DatasetFile&, const PoseGraph&)>& run);

}  // namespace cli
}  // namespace cairn

#endif  // CAIRN_CLI_DATASETS_H_
