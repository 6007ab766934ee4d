#ifndef CAIRN_CORE_GRAPH_IO_H_
#define CAIRN_CORE_GRAPH_IO_H_

#include <istream>
#include <string>
#include <vector>

#include "cairn/core/atomic_file.h"
#include "cairn/core/pose_graph.h"
#include "cairn/core/status.h"

namespace cairn {

enum class GraphFormat { kAuto, kG2o, kToro };

// Parses "auto", "g2o", "toro".
Status ParseGraphFormat(const std::string& name, GraphFormat* format);
// kG2o for ".g2o", kToro for ".graph"; kAuto passes through `path`'s extension.
Status ResolveGraphFormat(const std::string& path, GraphFormat format, GraphFormat* resolved);

struct ReadOptions {
  // Unknown tags are errors by default; when true each unknown tag is warned about once and its
  // lines are skipped (as g2o does).
  bool skip_unknown_tags = false;
  // Information matrices that are not positive definite are errors by default; when true they
  // are projected to the nearest positive-definite matrix (eigenvalue floor) and counted.
  bool repair_information = false;
};

struct ReadReport {
  int lines = 0;
  int repaired_information = 0;  // factors whose information was projected
  int skipped_lines = 0;         // lines of unknown tags (skip_unknown_tags)
  std::vector<std::string> skipped_tags;
  // The file had factors but no vertices: vertices were made from the factors and initialized
  // by composing measurements along a BFS spanning tree (InitializeFromSpanningTree).
  bool vertices_from_factors = false;
};

// Reads a graph file into `graph`, which must be empty. On error `graph` is left unchanged and
// the message names "path:line: TAG". `report` may be null.
Status ReadGraph(const std::string& path, GraphFormat format, const ReadOptions& options,
                 PoseGraph* graph, ReadReport* report);
// The same from a stream; `name` stands for the path in messages.
Status ReadGraphFromStream(std::istream& in, const std::string& name, GraphFormat format,
                           const ReadOptions& options, PoseGraph* graph, ReadReport* report);

// Writes `graph` in g2o format to `path` through a temporary file renamed into place, so a
// failure never leaves half a file. Lines read from a g2o file whose values are unchanged are
// written back verbatim. With `outputs`, staged there instead (published by its Commit,
// cairn/core/atomic_file.h).
Status WriteG2o(const PoseGraph& graph, const std::string& path, AtomicFileSet* outputs = nullptr);
void WriteG2oToStream(const PoseGraph& graph, std::ostream& out);

}  // namespace cairn

#endif  // CAIRN_CORE_GRAPH_IO_H_
