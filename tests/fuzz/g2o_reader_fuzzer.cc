// libFuzzer target: the input is a g2o file (see fuzz_graph_input.h for what is exercised).
#include <cstddef>
#include <cstdint>

#include "fuzz_graph_input.h"

CAIRN_GRAPH_READER_FUZZER("fuzz.g2o", cairn::GraphFormat::kG2o)
