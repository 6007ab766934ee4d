// Shared body of the reader fuzzers: the input bytes are a graph file. Each input is read with
// the default (strict) ReadOptions and with skip_unknown_tags + repair_information. A graph
// that is accepted is then written as g2o, that text must read back, and, if it has factors,
// it is optimized for a few iterations, so that data the readers let through is also checked
// against the writer and against Ceres (whose CHECKs abort: the fuzzer reports that as a crash).
#ifndef CAIRN_TESTS_FUZZ_FUZZ_GRAPH_INPUT_H_
#define CAIRN_TESTS_FUZZ_FUZZ_GRAPH_INPUT_H_

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <sstream>
#include <string>

#include <glog/logging.h>

#include "cairn/core/graph_io.h"
#include "cairn/core/pose_graph.h"
#include "cairn/factors/builtin_factors.h"
#include "cairn/solvers/optimizer.h"

namespace cairn::fuzz {

// Quiet: the library warns (glog WARNING) about repaired or skipped lines, which would flood the
// fuzzer's output. FATAL (CHECK failures) is still printed and still aborts.
inline void QuietLogging() { FLAGS_minloglevel = google::GLOG_ERROR; }

[[noreturn]] inline void Die(const char* what, const std::string& detail) {
  std::fprintf(stderr, "cairn fuzz: %s\n%s\n", what, detail.c_str());
  std::abort();
}

inline const FactorRegistry& BuiltinRegistry() {
  static const FactorRegistry* registry = [] {
    auto* r = new FactorRegistry;
    if (!RegisterBuiltinFactors(r).ok()) Die("RegisterBuiltinFactors failed", "");
    return r;
  }();
  return *registry;
}

inline void ReadAndExercise(const std::string& bytes, const std::string& name, GraphFormat format,
                            const ReadOptions& options) {
  const FactorRegistry& registry = BuiltinRegistry();
  PoseGraph graph(&registry);
  ReadReport report;
  std::istringstream in(bytes);
  const Status status = ReadGraphFromStream(in, name, format, options, &graph, &report);
  if (!status.ok()) {
    // On error the graph must be left unchanged (graph_io.h).
    if (!graph.vertices().empty() || !graph.factors().empty()) {
      Die("failed read left a non-empty graph", status.ToString());
    }
    return;
  }

  // Whatever was accepted must be writable as g2o and read back as the same graph.
  std::ostringstream out;
  WriteG2oToStream(graph, out);
  {
    PoseGraph reread(&registry);
    std::istringstream written(out.str());
    const Status reread_status =
        ReadGraphFromStream(written, "rewritten.g2o", GraphFormat::kG2o, options, &reread, nullptr);
    if (!reread_status.ok()) {
      Die("the g2o written for an accepted graph does not read back",
          reread_status.ToString() + "\n--- written ---\n" + out.str());
    }
    if (reread.vertices().size() != graph.vertices().size() ||
        reread.factors().size() != graph.factors().size()) {
      Die("the g2o written for an accepted graph reads back with other sizes", out.str());
    }
  }

  if (graph.factors().empty()) return;
  OptimizerOptions optimizer;
  optimizer.max_iterations = 3;
  optimizer.num_threads = 1;
  OptimizerSummary summary;
  // A failure Status is fine; an abort or a sanitizer report is not.
  (void)Optimize(&graph, optimizer, &summary);
  double chi2 = 0.0;
  (void)ComputeChi2(graph, &chi2);
}

inline void FuzzGraphBytes(const uint8_t* data, size_t size, const std::string& name,
                           GraphFormat format) {
  const std::string bytes(reinterpret_cast<const char*>(data), size);
  ReadAndExercise(bytes, name, format, ReadOptions());
  ReadOptions lenient;
  lenient.skip_unknown_tags = true;
  lenient.repair_information = true;
  ReadAndExercise(bytes, name, format, lenient);
}

}  // namespace cairn::fuzz

// A reader's libFuzzer entry points: logging quieted once, then each input read as the file
// `name` in `format` (FuzzGraphBytes).
#define CAIRN_GRAPH_READER_FUZZER(name, format)                             \
  extern "C" int LLVMFuzzerInitialize(int* /*argc*/, char*** /*argv*/) {    \
    cairn::fuzz::QuietLogging();                                            \
    return 0;                                                               \
  }                                                                         \
  extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) { \
    cairn::fuzz::FuzzGraphBytes(data, size, name, format);                  \
    return 0;                                                               \
  }

#endif  // CAIRN_TESTS_FUZZ_FUZZ_GRAPH_INPUT_H_
