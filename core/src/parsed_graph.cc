#include "parsed_graph.h"

#include <algorithm>
#include <utility>

#include <glog/logging.h>

#include "cairn/core/information.h"
#include "cairn/core/spanning_tree.h"
#include "cairn/core/text_fields.h"

namespace cairn {

std::string Location(const std::string& name, int line, std::string_view tag) {
  return name + ":" + std::to_string(line) + ": " + EscapeForMessage(tag);
}

namespace internal {

Status HandleUnknownTag(const std::string& name, int line, std::string_view tag,
                        const ReadOptions& options, ReadReport* report) {
  if (!options.skip_unknown_tags) {
    return Status::InvalidArgument(Location(name, line, tag) +
                                   ": unknown tag (--skip_unknown_tags skips such lines)");
  }
  ++report->skipped_lines;
  const std::string tag_text(tag);
  if (std::find(report->skipped_tags.begin(), report->skipped_tags.end(), tag_text) ==
      report->skipped_tags.end()) {
    LOG(WARNING) << Location(name, line, tag) << ": unknown tag, skipping its lines";
    report->skipped_tags.push_back(tag_text);
  }
  return Status::Ok();
}

std::string TaggedLine::location() const { return Location(file, number, tag); }

Status TaggedLine::At(Status status) const {
  return status.ok() ? status : status.WithPrefix(location());
}

Status ForEachTaggedLine(std::istream& in, const ReadOptions& options, ParsedGraph* parsed,
                         ReadReport* report, const TaggedLineParser& parse) {
  const auto visit = [&](int number, const std::vector<std::string_view>& fields,
                         const std::string& text) {
    const TaggedLine line{
        parsed->name, number, fields[0], {fields.begin() + 1, fields.end()}, text};
    bool known = true;
    CAIRN_RETURN_IF_ERROR(parse(line, &known));
    return known ? Status::Ok() : HandleUnknownTag(parsed->name, number, line.tag, options, report);
  };
  return ForEachDataLine(in, parsed->name, visit, &report->lines);
}

Status AssembleGraph(ParsedGraph parsed, const ReadOptions& options, PoseGraph* graph,
                     ReadReport* report) {
  if (!graph->vertices().empty() || !graph->factors().empty()) {
    return Status::FailedPrecondition("reading into a graph that is not empty");
  }
  if (parsed.vertices.empty() && parsed.factors.empty()) {
    return Status::InvalidArgument(parsed.name + ": empty file: no vertices and no factors");
  }
  PoseGraph assembled(&graph->registry());
  for (ParsedGraph::VertexLine& item : parsed.vertices) {
    CAIRN_RETURN_IF_ERROR(assembled.AddVertex(std::move(item.vertex))
                              .WithPrefix(Location(parsed.name, item.line, item.tag)));
  }
  const bool vertices_from_factors = parsed.vertices.empty();
  if (vertices_from_factors) {
    // Edges-only file: one vertex per id, of the variable type its first factor declares, at
    // that type's identity.
    for (const ParsedGraph::FactorLine& item : parsed.factors) {
      const FactorType* type = graph->registry().Find(item.factor.tag);
      for (size_t i = 0; i < item.factor.vertices.size(); ++i) {
        const VertexId id = item.factor.vertices[i];
        if (assembled.FindVertex(id) != nullptr) continue;
        Vertex vertex;
        vertex.id = id;
        vertex.tag = type->vertex_types[i];
        if (const VariableType* variable = graph->registry().FindVariable(vertex.tag)) {
          std::copy(variable->identity.begin(), variable->identity.end(), vertex.estimate.begin());
        }
        CAIRN_RETURN_IF_ERROR(assembled.AddVertex(std::move(vertex))
                                  .WithPrefix(Location(parsed.name, item.line, item.tag)));
      }
    }
  }
  for (ParsedGraph::FactorLine& item : parsed.factors) {
    const std::string location = Location(parsed.name, item.line, item.tag);
    const FactorType* type = graph->registry().Find(item.factor.tag);
    if (options.repair_information &&
        !ValidateInformation(item.factor.information, type->error_size).ok() &&
        item.factor.information.rows() == type->error_size && item.factor.information.allFinite()) {
      RepairInformation(&item.factor.information);
      ++report->repaired_information;
      item.factor.source_text.clear();  // the line no longer says what the factor holds
    }
    // AddFactor's messages start with the factor's tag; name the file's tag only if it differs
    // (TORO's EDGE2 is read as EDGE_SE2).
    const std::string prefix = item.tag == item.factor.tag
                                   ? parsed.name + ":" + std::to_string(item.line)
                                   : location + " (as " + item.factor.tag + ")";
    CAIRN_RETURN_IF_ERROR(assembled.AddFactor(std::move(item.factor)).WithPrefix(prefix));
  }
  for (const ParsedGraph::FixLine& item : parsed.fixed) {
    CAIRN_RETURN_IF_ERROR(
        assembled.SetFixed(item.id, true).WithPrefix(Location(parsed.name, item.line, "FIX")));
  }
  if (vertices_from_factors) {
    CAIRN_RETURN_IF_ERROR(InitializeFromSpanningTree(&assembled));
    report->vertices_from_factors = true;
  }
  if (report->repaired_information > 0) {
    LOG(WARNING) << parsed.name << ": projected " << report->repaired_information
                 << " information matrices to the nearest positive-definite matrix";
  }
  *graph = std::move(assembled);
  return Status::Ok();
}

}  // namespace internal
}  // namespace cairn
