// libFuzzer target: the input is a g2o file (see fuzz_graph_input.h for what is exercised).
#include <cstddef>
#include <cstdint>

#include "fuzz_graph_input.h"

extern "C" int LLVMFuzzerInitialize(int* /*argc*/, char*** /*argv*/) {
  cairn::fuzz::QuietLogging();
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  cairn::fuzz::FuzzGraphBytes(data, size, "fuzz.g2o", cairn::GraphFormat::kG2o);
  return 0;
}
