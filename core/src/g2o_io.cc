// g2o text format: one item per line, "TAG fields...", '#' comments, blank lines.
//   any registered variable tag: "TAG id values..." (VERTEX_SE2, VERTEX_XY, a plugin's), see
//     VariableType
//   FIX id [id ...]
//   PARAMS_SE3OFFSET id x y z qx qy qz qw   (g2o's sensor offset; see ParseSE3Offset)
//   any registered factor tag (EDGE_SE2, EDGE_SE2_XY, a plugin's), see FactorType.
#include <algorithm>
#include <cmath>
#include <ostream>
#include <string>

#include <Eigen/Core>

#include "cairn/core/graph_io.h"
#include "cairn/core/text_fields.h"
#include "parsed_graph.h"

namespace cairn::internal {
namespace {

constexpr char kFixTag[] = "FIX";
constexpr char kSE3OffsetTag[] = "PARAMS_SE3OFFSET";
// Written first when a factor type carries_se3_offset: cairn writes them with offset id 0.
constexpr char kIdentitySE3OffsetLine[] = "PARAMS_SE3OFFSET 0 0 0 0 0 0 0 1";

// g2o's "PARAMS_SE3OFFSET id x y z qx qy qz qw" (g2o/types/slam3d/parameter_se3_offset.cpp):
// the sensor pose in the vertex frame that g2o's SE3 edges (priors, point observations) refer to
// by id. cairn has no sensor offsets: its factor types that carry_se3_offset read only offset
// id 0 and take it as the identity (what g2o writes for a plain prior). So offset 0 must be the
// identity (translation and quaternion vector part within 1e-9, quaternion normalized as g2o
// does); other ids are checked for syntax and dropped, nothing cairn reads refers to them.
Status ParseSE3Offset(const std::vector<std::string_view>& fields, const FactorRegistry& registry) {
  if (fields.size() != 8) {
    return Status::InvalidArgument("expected 8 fields after the tag (id x y z qx qy qz qw), got " +
                                   std::to_string(fields.size()));
  }
  VertexId id = 0;
  CAIRN_RETURN_IF_ERROR(ParseVertexId(fields[0], &id));
  double offset[7];
  for (int i = 0; i < 7; ++i) CAIRN_RETURN_IF_ERROR(ParseFiniteDouble(fields[i + 1], &offset[i]));
  if (id != 0) return Status::Ok();
  const double norm = Eigen::Map<const Eigen::Vector4d>(offset + 3).stableNorm();
  const bool identity = norm > 1e-12 && std::isfinite(norm) && std::abs(offset[0]) <= 1e-9 &&
                        std::abs(offset[1]) <= 1e-9 && std::abs(offset[2]) <= 1e-9 &&
                        std::abs(offset[3]) <= 1e-9 * norm && std::abs(offset[4]) <= 1e-9 * norm &&
                        std::abs(offset[5]) <= 1e-9 * norm;
  if (!identity) {
    std::string tags;
    for (const std::string& tag : registry.Tags()) {
      if (registry.Find(tag)->carries_se3_offset) tags += (tags.empty() ? "" : ", ") + tag;
    }
    return Status::InvalidArgument(
        "offset 0 is not the identity: cairn's factors with an SE3 offset id (" +
        (tags.empty() ? std::string("none registered") : tags) +
        ") have no sensor offset and read offset id 0 as the identity");
  }
  return Status::Ok();
}

bool NeedsIdentitySE3Offset(const PoseGraph& graph) {
  for (const Factor& factor : graph.factors()) {
    if (graph.registry().Find(factor.tag)->carries_se3_offset) return true;
  }
  return false;
}

// The current estimate equals what the vertex's source line says (after the normalization
// reading applies, NormalizeEstimate).
bool SourceLineIsCurrent(const Vertex& vertex, const VariableType& type) {
  if (vertex.source_text.empty()) return false;
  const std::vector<std::string_view> fields = SplitFields(vertex.source_text);
  if (fields.empty() || fields[0] != type.tag) return false;
  Vertex parsed;
  if (!ParseG2oVertex(type, {fields.begin() + 1, fields.end()}, &parsed).ok()) return false;
  if (!NormalizeEstimate(type, parsed.estimate.data()).ok()) return false;
  return parsed.id == vertex.id &&
         std::equal(parsed.estimate.begin(), parsed.estimate.begin() + type.ambient_size,
                    vertex.estimate.begin());
}

}  // namespace

Status ParseG2o(std::istream& in, const FactorRegistry& registry, const ReadOptions& options,
                ParsedGraph* parsed, ReadReport* report) {
  const auto parse_line = [&](const TaggedLine& line, bool* known) {
    const std::string_view tag = line.tag;
    if (const VariableType* variable = registry.FindVariable(tag)) {
      ParsedGraph::VertexLine item{Vertex(), line.number, std::string(tag)};
      CAIRN_RETURN_IF_ERROR(line.At(ParseG2oVertex(*variable, line.fields, &item.vertex)));
      item.vertex.source_text = line.text;
      parsed->vertices.push_back(std::move(item));
    } else if (tag == kFixTag) {
      if (line.fields.empty()) return Status::InvalidArgument(line.location() + ": no vertex id");
      for (std::string_view field : line.fields) {
        ParsedGraph::FixLine item{0, line.number};
        CAIRN_RETURN_IF_ERROR(line.At(ParseVertexId(field, &item.id)));
        parsed->fixed.push_back(item);
      }
    } else if (tag == kSE3OffsetTag) {
      CAIRN_RETURN_IF_ERROR(line.At(ParseSE3Offset(line.fields, registry)));
    } else if (const FactorType* type = registry.Find(tag)) {
      ParsedGraph::FactorLine item{Factor(), line.number, std::string(tag)};
      CAIRN_RETURN_IF_ERROR(line.At(ParseFactorLine(*type, line.fields, &item.factor)));
      item.factor.source_text = line.text;
      parsed->factors.push_back(std::move(item));
    } else {
      *known = false;
    }
    return Status::Ok();
  };
  return ForEachTaggedLine(in, options, parsed, report, parse_line);
}

}  // namespace cairn::internal

namespace cairn {

Status ParseG2oVertex(const VariableType& type, const std::vector<std::string_view>& fields,
                      Vertex* vertex) {
  const size_t size = type.ambient_size;
  if (type.parse ? fields.empty() : fields.size() != size + 1) {
    return Status::InvalidArgument(
        "expected " +
        (type.parse ? std::string("an id and values") : std::to_string(size + 1) + " fields") +
        " after the tag (id and " + std::to_string(size) + " values), got " +
        std::to_string(fields.size()));
  }
  vertex->tag = type.tag;
  CAIRN_RETURN_IF_ERROR(ParseVertexId(fields[0], &vertex->id));
  const std::vector<std::string_view> values(fields.begin() + 1, fields.end());
  return type.parse ? type.parse(values, vertex->estimate.data())
                    : ParseVariableFields(type, values, vertex->estimate.data());
}

void WriteG2oToStream(const PoseGraph& graph, std::ostream& out) {
  // g2o resolves an edge's parameter when it reads the edge: the offset comes first.
  if (internal::NeedsIdentitySE3Offset(graph)) out << internal::kIdentitySE3OffsetLine << '\n';
  for (const Vertex& vertex : graph.vertices()) {
    const VariableType& type = graph.VariableTypeOf(vertex);
    if (internal::SourceLineIsCurrent(vertex, type)) {
      out << vertex.source_text << '\n';
      continue;
    }
    out << type.tag << ' ' << vertex.id << ' '
        << (type.write ? type.write(vertex.estimate.data())
                       : WriteVariableFields(type, vertex.estimate.data()))
        << '\n';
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
    out << factor.tag << ' '
        << (type->write ? type->write(factor) : WriteFactorFields(*type, factor)) << '\n';
  }
}

}  // namespace cairn
