#include "cairn/core/graph_io.h"

#include <fstream>
#include <sstream>

#include "cairn/core/atomic_file.h"
#include "cairn/core/enum_names.h"

#include "parsed_graph.h"

namespace cairn {
namespace {

bool EndsWith(const std::string& text, const std::string& suffix) {
  return text.size() >= suffix.size() &&
         text.compare(text.size() - suffix.size(), suffix.size(), suffix) == 0;
}

}  // namespace

constexpr internal::EnumName<GraphFormat> kGraphFormatNames[] = {
    {GraphFormat::kAuto, "auto"}, {GraphFormat::kG2o, "g2o"}, {GraphFormat::kToro, "toro"}};

Status ParseGraphFormat(const std::string& name, GraphFormat* format) {
  return internal::ParseEnumName(name, kGraphFormatNames, "format", format);
}

Status ResolveGraphFormat(const std::string& path, GraphFormat format, GraphFormat* resolved) {
  if (format != GraphFormat::kAuto) {
    *resolved = format;
  } else if (EndsWith(path, ".g2o")) {
    *resolved = GraphFormat::kG2o;
  } else if (EndsWith(path, ".graph")) {
    *resolved = GraphFormat::kToro;
  } else {
    return Status::InvalidArgument(path +
                                   ": cannot tell the format from the extension "
                                   "(.g2o or .graph); give it explicitly");
  }
  return Status::Ok();
}

Status ReadGraphFromStream(std::istream& in, const std::string& name, GraphFormat format,
                           const ReadOptions& options, PoseGraph* graph, ReadReport* report) {
  ReadReport local_report;
  if (report == nullptr) report = &local_report;
  *report = ReadReport();
  GraphFormat resolved;
  CAIRN_RETURN_IF_ERROR(ResolveGraphFormat(name, format, &resolved));
  internal::ParsedGraph parsed;
  parsed.name = name;
  if (resolved == GraphFormat::kG2o) {
    CAIRN_RETURN_IF_ERROR(internal::ParseG2o(in, graph->registry(), options, &parsed, report));
  } else {
    CAIRN_RETURN_IF_ERROR(internal::ParseToro(in, graph->registry(), options, &parsed, report));
  }
  return internal::AssembleGraph(std::move(parsed), options, graph, report);
}

Status ReadGraph(const std::string& path, GraphFormat format, const ReadOptions& options,
                 PoseGraph* graph, ReadReport* report) {
  std::ifstream in(path);
  if (!in) return Status::NotFound(path + ": cannot open for reading");
  return ReadGraphFromStream(in, path, format, options, graph, report);
}

Status WriteG2o(const PoseGraph& graph, const std::string& path, AtomicFileSet* outputs) {
  std::ostringstream out;
  WriteG2oToStream(graph, out);
  return WriteOrStage(outputs, path, out.str());
}

}  // namespace cairn
