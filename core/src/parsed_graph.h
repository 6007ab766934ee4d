#ifndef CAIRN_CORE_SRC_PARSED_GRAPH_H_
#define CAIRN_CORE_SRC_PARSED_GRAPH_H_

#include <functional>
#include <istream>
#include <string>
#include <string_view>
#include <vector>

#include "cairn/core/g2o_vertex.h"
#include "cairn/core/graph_io.h"
#include "cairn/core/pose_graph.h"
#include "cairn/core/status.h"

namespace cairn::internal {

// What a reader parsed from a file, with line numbers, before it is checked as a graph.
struct ParsedGraph {
  std::string name;  // file path for messages
  struct VertexLine {
    Vertex vertex;
    int line;
    std::string tag;
  };
  struct FactorLine {
    Factor factor;
    int line;
    std::string tag;  // as written in the file (TORO's EDGE2 becomes an EDGE_SE2 factor)
  };
  struct FixLine {
    VertexId id;
    int line;
  };
  std::vector<VertexLine> vertices;
  std::vector<FactorLine> factors;
  std::vector<FixLine> fixed;
};

// Handles an unknown tag per options: an error, or a one-time warning and a skipped line.
Status HandleUnknownTag(const std::string& name, int line, std::string_view tag,
                        const ReadOptions& options, ReadReport* report);

// A data line of a graph file as a reader's parser sees it.
struct TaggedLine {
  const std::string& file;               // the file's name in messages
  int number;                            // from 1
  std::string_view tag;                  // its first field
  std::vector<std::string_view> fields;  // the fields after the tag
  const std::string& text;               // the whole line, without a trailing CR

  // "file:line: TAG", its messages' prefix (built only for a message).
  std::string location() const;
  // `status` prefixed with location() when it is an error; OK as it is.
  Status At(Status status) const;
};

// Called for each data line; sets *known = false for a tag it does not read (*known is true on
// entry).
using TaggedLineParser = std::function<Status(const TaggedLine& line, bool* known)>;

// The graph readers' line loop (ForEachDataLine over `in`, named parsed->name): each data line
// to `parse`, a line of a tag it does not know to HandleUnknownTag; report->lines at the end.
Status ForEachTaggedLine(std::istream& in, const ReadOptions& options, ParsedGraph* parsed,
                         ReadReport* report, const TaggedLineParser& parse);

// Adds everything to an empty graph built on `registry`, checking every item; a file with
// factors and no vertices gets vertices initialized along a spanning tree. On error `graph`
// is untouched.
Status AssembleGraph(ParsedGraph parsed, const ReadOptions& options, PoseGraph* graph,
                     ReadReport* report);

// Format-specific parsers into a ParsedGraph (g2o_io.cc, toro_io.cc).
Status ParseG2o(std::istream& in, const FactorRegistry& registry, const ReadOptions& options,
                ParsedGraph* parsed, ReadReport* report);
Status ParseToro(std::istream& in, const FactorRegistry& registry, const ReadOptions& options,
                 ParsedGraph* parsed, ReadReport* report);

}  // namespace cairn::internal

#endif  // CAIRN_CORE_SRC_PARSED_GRAPH_H_
