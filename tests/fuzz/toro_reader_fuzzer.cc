// libFuzzer target: the input is a TORO / HOG-Man .graph file (see fuzz_graph_input.h for what
// is exercised).
#include <cstddef>
#include <cstdint>

#include "fuzz_graph_input.h"

extern "C" int LLVMFuzzerInitialize(int* /*argc*/, char*** /*argv*/) {
  cairn::fuzz::QuietLogging();
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  cairn::fuzz::FuzzGraphBytes(data, size, "fuzz.graph", cairn::GraphFormat::kToro);
  return 0;
}
