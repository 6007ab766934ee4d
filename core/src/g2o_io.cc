// g2o text format: one item per line, "TAG fields...", '#' comments, blank lines.
//   VERTEX_SE2 id x y theta
//   VERTEX_SE3:QUAT id x y z qx qy qz qw
//   FIX id [id ...]
//   any registered factor tag (EDGE_SE2, EDGE_SE3:QUAT, a plugin's), see FactorType.
#include <algorithm>
#include <cmath>
#include <ostream>
#include <string>

#include "cairn/core/graph_io.h"
#include "cairn/core/text_fields.h"
#include "parsed_graph.h"

namespace cairn::internal {
namespace {

constexpr char kVertexSE2Tag[] = "VERTEX_SE2";
constexpr char kVertexSE3Tag[] = "VERTEX_SE3:QUAT";
constexpr char kFixTag[] = "FIX";

const char* VertexTag(VertexKind kind) {
  return kind == VertexKind::kSE2 ? kVertexSE2Tag : kVertexSE3Tag;
}

// The current estimate equals what the vertex's source line says (after normalization).
bool SourceLineIsCurrent(const Vertex& vertex, const FactorRegistry& registry) {
  if (vertex.source_text.empty()) return false;
  const std::vector<std::string_view> fields = SplitFields(vertex.source_text);
  if (fields.empty() || fields[0] != VertexTag(vertex.kind)) return false;
  Vertex parsed;
  if (!ParseG2oVertex(fields[0], {fields.begin() + 1, fields.end()}, &parsed).ok()) return false;
  // The same normalization as reading (PoseGraph::AddVertex).
  PoseGraph scratch(&registry);
  if (!scratch.AddVertex(parsed).ok()) return false;
  const Vertex& normalized = scratch.vertices().front();
  const int size = AmbientSize(vertex.kind);
  return normalized.id == vertex.id &&
         std::equal(normalized.estimate.begin(), normalized.estimate.begin() + size,
                    vertex.estimate.begin());
}

}  // namespace

bool IsG2oVertexTag(std::string_view tag) { return tag == kVertexSE2Tag || tag == kVertexSE3Tag; }

Status ParseG2oVertex(std::string_view tag, const std::vector<std::string_view>& fields,
                      Vertex* vertex) {
  vertex->kind = tag == kVertexSE2Tag ? VertexKind::kSE2 : VertexKind::kSE3;
  const size_t size = AmbientSize(vertex->kind);
  if (fields.size() != size + 1) {
    return Status::InvalidArgument("expected " + std::to_string(size + 1) +
                                   " fields after the tag (id and " + std::to_string(size) +
                                   " values), got " + std::to_string(fields.size()));
  }
  CAIRN_RETURN_IF_ERROR(ParseVertexId(fields[0], &vertex->id));
  for (size_t i = 0; i < size; ++i) {
    CAIRN_RETURN_IF_ERROR(ParseFiniteDouble(fields[i + 1], &vertex->estimate[i]));
  }
  return Status::Ok();
}

Status ParseG2o(std::istream& in, const FactorRegistry& registry, const ReadOptions& options,
                ParsedGraph* parsed, ReadReport* report) {
  std::string text;
  int line = 0;
  while (std::getline(in, text)) {
    ++line;
    if (!text.empty() && text.back() == '\r') text.pop_back();
    const std::vector<std::string_view> fields = SplitFields(text);
    if (fields.empty() || fields[0].front() == '#') continue;
    const std::string_view tag = fields[0];
    const std::vector<std::string_view> rest(fields.begin() + 1, fields.end());
    if (IsG2oVertexTag(tag)) {
      ParsedGraph::VertexLine item{Vertex(), line, std::string(tag)};
      CAIRN_RETURN_IF_ERROR(
          ParseG2oVertex(tag, rest, &item.vertex).WithPrefix(Location(parsed->name, line, tag)));
      item.vertex.source_text = text;
      parsed->vertices.push_back(std::move(item));
    } else if (tag == kFixTag) {
      if (rest.empty()) {
        return Status::InvalidArgument(Location(parsed->name, line, tag) + ": no vertex id");
      }
      for (std::string_view field : rest) {
        ParsedGraph::FixLine item{0, line};
        CAIRN_RETURN_IF_ERROR(
            ParseVertexId(field, &item.id).WithPrefix(Location(parsed->name, line, tag)));
        parsed->fixed.push_back(item);
      }
    } else if (const FactorType* type = registry.Find(tag)) {
      ParsedGraph::FactorLine item{Factor(), line, std::string(tag)};
      CAIRN_RETURN_IF_ERROR(ParseRegisteredFactor(*type, rest, &item.factor)
                                .WithPrefix(Location(parsed->name, line, tag)));
      item.factor.source_text = text;
      parsed->factors.push_back(std::move(item));
    } else {
      CAIRN_RETURN_IF_ERROR(HandleUnknownTag(parsed->name, line, tag, options, report));
    }
  }
  if (in.bad()) return Status::IoError(parsed->name + ": read failed after line " + std::to_string(line));
  report->lines = line;
  return Status::Ok();
}

}  // namespace cairn::internal

namespace cairn {

void WriteG2oToStream(const PoseGraph& graph, std::ostream& out) {
  for (const Vertex& vertex : graph.vertices()) {
    if (internal::SourceLineIsCurrent(vertex, graph.registry())) {
      out << vertex.source_text << '\n';
      continue;
    }
    out << internal::VertexTag(vertex.kind) << ' ' << vertex.id;
    for (int i = 0; i < AmbientSize(vertex.kind); ++i) out << ' ' << FormatDouble(vertex.estimate[i]);
    out << '\n';
  }
  for (const Vertex& vertex : graph.vertices()) {
    if (vertex.fixed) out << internal::kFixTag << ' ' << vertex.id << '\n';
  }
  for (const Factor& factor : graph.factors()) {
    if (!factor.source_text.empty()) {
      out << factor.source_text << '\n';
      continue;
    }
    const FactorType* type = graph.registry().Find(factor.tag);
    out << factor.tag << ' ' << (type->write ? type->write(factor) : WriteFactorFields(*type, factor))
        << '\n';
  }
}

}  // namespace cairn
