// libFuzzer target: the input is a TORO / HOG-Man .graph file (see fuzz_graph_input.h for what
// is exercised).
#include <cstddef>
#include <cstdint>

#include "fuzz_graph_input.h"

CAIRN_GRAPH_READER_FUZZER("fuzz.graph", cairn::GraphFormat::kToro)
