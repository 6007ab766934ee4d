// libFuzzer target: the input is a candidate loop-closure file (g2o edge lines, "CANDIDATE
// name" lines) read against a fixed SE2 graph and a fixed SE3 graph (ten poses each, ids 0..9);
// accepted sets are ranked by information gain as cairn_analyze --candidates does.
#include <cstddef>
#include <cstdint>
#include <sstream>
#include <string>
#include <vector>

#include "cairn/analysis/edge_weights.h"
#include "cairn/analysis/information_gain.h"
#include "fuzz_graph_input.h"

namespace {

// A chain of ten poses, 0..9, one metre apart, with a loop closure 0-9.
cairn::PoseGraph Chain(bool se3) {
  std::ostringstream text;
  for (int i = 0; i < 10; ++i) {
    if (se3) {
      text << "VERTEX_SE3:QUAT " << i << ' ' << i << " 0 0 0 0 0 1\n";
    } else {
      text << "VERTEX_SE2 " << i << ' ' << i << " 0 0\n";
    }
  }
  for (int i = 0; i < 10; ++i) {
    const int j = (i + 1) % 10;
    const double dx = j == 0 ? -9.0 : 1.0;
    if (se3) {
      text << "EDGE_SE3:QUAT " << i << ' ' << j << ' ' << dx
           << " 0 0 0 0 0 1 1 0 0 0 0 0 1 0 0 0 0 1 0 0 0 1 0 0 1 0 1\n";
    } else {
      text << "EDGE_SE2 " << i << ' ' << j << ' ' << dx << " 0 0 1 0 0 1 0 1\n";
    }
  }
  cairn::PoseGraph graph(&cairn::fuzz::BuiltinRegistry());
  std::istringstream in(text.str());
  const cairn::Status status = cairn::ReadGraphFromStream(in, "chain.g2o", cairn::GraphFormat::kG2o,
                                                          cairn::ReadOptions(), &graph, nullptr);
  if (!status.ok()) cairn::fuzz::Die("the fixed chain does not read", status.ToString());
  return graph;
}

void ReadAndRank(const std::string& bytes, const cairn::PoseGraph& graph) {
  std::istringstream in(bytes);
  std::vector<cairn::CandidateSet> sets;
  if (!cairn::ReadCandidateSetsFromStream(in, "fuzz.candidates", graph, &sets).ok()) return;
  std::vector<cairn::InformationGain> ranked;
  (void)cairn::RankCandidateSets(graph, sets, cairn::WeightRule::kGeometricMean, &ranked);
}

}  // namespace

extern "C" int LLVMFuzzerInitialize(int* /*argc*/, char*** /*argv*/) {
  cairn::fuzz::QuietLogging();
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  static const cairn::PoseGraph* se2 = new cairn::PoseGraph(Chain(false));
  static const cairn::PoseGraph* se3 = new cairn::PoseGraph(Chain(true));
  const std::string bytes(reinterpret_cast<const char*>(data), size);
  ReadAndRank(bytes, *se2);
  ReadAndRank(bytes, *se3);
  return 0;
}
