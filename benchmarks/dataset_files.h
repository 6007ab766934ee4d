#ifndef CAIRN_BENCHMARKS_DATASET_FILES_H_
#define CAIRN_BENCHMARKS_DATASET_FILES_H_

#include <string>
#include <vector>

#include "cairn/core/status.h"

namespace cairn {
namespace internal {

struct DatasetFile {
  std::string name;  // base name without extension ("sphere2500"); the file name if two share it
  std::string path;  // empty: a requested name with no file in the directory
};

// Splits "a,b, c" into {"a", "b", "c"}; blanks and repeats are dropped.
std::vector<std::string> SplitDatasetNames(const std::string& list);

// The graph files (.g2o, .graph) in `dir`, sorted by file name. With `names` non-empty, only the
// files whose base name (or file name) is listed, in the order listed; a listed name without a
// file gives an entry with an empty path. Fails only when `dir` is not a readable directory.
Status FindDatasets(const std::string& dir, const std::vector<std::string>& names,
                    std::vector<DatasetFile>* datasets);

}  // namespace internal
}  // namespace cairn

#endif  // CAIRN_BENCHMARKS_DATASET_FILES_H_
