// cairn.read_graph, cairn.parse_graph, cairn.write_graph, cairn.ReadReport.
#include <sstream>
#include <string>
#include <tuple>

#include <pybind11/stl.h>

#include "bindings.h"
#include "cairn/core/graph_io.h"
#include "errors.h"
#include "graph_handle.h"

namespace cairn {
namespace python {

namespace py = pybind11;

namespace {

ReadOptions MakeReadOptions(bool skip_unknown_tags, bool repair_information) {
  ReadOptions options;
  options.skip_unknown_tags = skip_unknown_tags;
  options.repair_information = repair_information;
  return options;
}

GraphFormat FormatOf(const std::string& name) {
  GraphFormat format;
  ThrowIfError(ParseGraphFormat(name, &format).WithPrefix("format"));
  return format;
}

std::tuple<GraphHandle, ReadReport> ReadWithReport(const std::string& path,
                                                   const std::string& format,
                                                   bool skip_unknown_tags, bool repair_information,
                                                   RegistryPtr registry) {
  const GraphFormat graph_format = FormatOf(format);
  GraphHandle handle(RegistryOrDefault(std::move(registry)));
  ReadReport report;
  ThrowIfError(ReadGraph(path, graph_format, MakeReadOptions(skip_unknown_tags, repair_information),
                         &handle.graph, &report));
  return {std::move(handle), report};
}

constexpr char kReadDoc[] = R"doc(
Reads a g2o (.g2o) or TORO (.graph) file; `format` is "auto" (by extension), "g2o" or "toro".
Raises cairn.InvalidArgumentError "path:line: TAG: ..." for a malformed line, an unknown tag
(unless skip_unknown_tags), a non-positive-definite information matrix (unless
repair_information), a dangling vertex id; cairn.IoError for a file that cannot be read.
Plugins' tags are read through `registry` (default: default_registry()).)doc";

}  // namespace

void BindIo(py::module_& m) {
  py::class_<ReadReport>(m, "ReadReport", "What read_graph_with_report found besides the graph.")
      .def_readonly("lines", &ReadReport::lines)
      .def_readonly("repaired_information", &ReadReport::repaired_information,
                    "factors whose information was projected to positive definite")
      .def_readonly("skipped_lines", &ReadReport::skipped_lines,
                    "lines of unknown tags (skip_unknown_tags)")
      .def_readonly("skipped_tags", &ReadReport::skipped_tags)
      .def_readonly("vertices_from_factors", &ReadReport::vertices_from_factors,
                    "the file had no vertex lines: vertices were made from the factors");

  m.def(
      "read_graph",
      [](const std::string& path, const std::string& format, bool skip_unknown_tags,
         bool repair_information, RegistryPtr registry) {
        return std::get<0>(ReadWithReport(path, format, skip_unknown_tags, repair_information,
                                          std::move(registry)));
      },
      py::arg("path"), py::arg("format") = "auto", py::kw_only(),
      py::arg("skip_unknown_tags") = false, py::arg("repair_information") = false,
      py::arg("registry") = py::none(), kReadDoc);
  m.def("read_graph_with_report", &ReadWithReport, py::arg("path"), py::arg("format") = "auto",
        py::kw_only(), py::arg("skip_unknown_tags") = false, py::arg("repair_information") = false,
        py::arg("registry") = py::none(),
        "read_graph, also returning its ReadReport: (graph, report).");
  m.def(
      "parse_graph",
      [](const std::string& text, const std::string& name, const std::string& format,
         bool skip_unknown_tags, bool repair_information, RegistryPtr registry) {
        GraphHandle handle(RegistryOrDefault(std::move(registry)));
        std::istringstream in(text);
        ThrowIfError(ReadGraphFromStream(in, name, FormatOf(format),
                                         MakeReadOptions(skip_unknown_tags, repair_information),
                                         &handle.graph, nullptr));
        return handle;
      },
      py::arg("text"), py::arg("name") = "<string>.g2o", py::arg("format") = "auto", py::kw_only(),
      py::arg("skip_unknown_tags") = false, py::arg("repair_information") = false,
      py::arg("registry") = py::none(),
      "read_graph from a string; `name` stands for the path in messages (and, with format "
      "'auto', gives the format by its extension).");
  m.def(
      "write_graph",
      [](const GraphHandle& graph, const std::string& path) {
        ThrowIfError(WriteG2o(graph.graph, path));
      },
      py::arg("graph"), py::arg("path"),
      "Writes the graph in g2o format, through a temporary file renamed into place (a failure "
      "never leaves half a file).");
  m.def(
      "g2o_string",
      [](const GraphHandle& graph) {
        std::ostringstream out;
        WriteG2oToStream(graph.graph, out);
        return out.str();
      },
      py::arg("graph"), "The graph as g2o text.");
}

}  // namespace python
}  // namespace cairn
