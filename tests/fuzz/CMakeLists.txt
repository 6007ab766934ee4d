# libFuzzer targets: the graph readers (and, on inputs they accept, the g2o writer and the
# optimizer), whole-graph checks of an accepted g2o file (graph_checks), the TUM reader with
# the evaluation and the candidate-set reader with the ranking. Only built with -DCAIRN_BUILD_FUZZERS=ON and clang, e.g.
#
#   CC=clang CXX=clang++ cmake -S . -B build-fuzz -DCAIRN_BUILD_FUZZERS=ON \
#     -DCAIRN_BUILD_TESTS=OFF -DCAIRN_BUILD_EXAMPLES=OFF -DCAIRN_BUILD_BENCHMARKS=OFF
#   cmake --build build-fuzz -j2
#   build-fuzz/tests/fuzz/g2o_reader_fuzzer -max_total_time=30 tests/fuzz/corpus/g2o
#
# .ci/run runs each fuzzer for its budget on its seed corpus in corpus/<fuzzer>/ (slices of the
# datasets, a few KB each).
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR
    "CAIRN_BUILD_FUZZERS needs clang (libFuzzer), but the C++ compiler is "
    "${CMAKE_CXX_COMPILER_ID} (${CMAKE_CXX_COMPILER}). Configure a fresh build directory with "
    "CC=clang CXX=clang++ (Debian: apt-get install clang libclang-rt-14-dev).")
endif()

set(CAIRN_FUZZ_SANITIZERS address,undefined)
# The library is instrumented for coverage and the sanitizers (fuzzer-no-link: no main); the
# fuzzer executables get libFuzzer's main. UB is fatal so the fuzzer sees it as a crash.
set(CAIRN_FUZZ_LIBRARY_FLAGS
  -fsanitize=fuzzer-no-link,${CAIRN_FUZZ_SANITIZERS} -fno-sanitize-recover=all -fno-omit-frame-pointer -g)
set(CAIRN_FUZZ_EXECUTABLE_FLAGS
  -fsanitize=fuzzer,${CAIRN_FUZZ_SANITIZERS} -fno-sanitize-recover=all -fno-omit-frame-pointer -g)

include(CheckCXXSourceCompiles)
set(CMAKE_REQUIRED_FLAGS "-fsanitize=fuzzer,${CAIRN_FUZZ_SANITIZERS}")
set(CMAKE_REQUIRED_LINK_OPTIONS "-fsanitize=fuzzer,${CAIRN_FUZZ_SANITIZERS}")
check_cxx_source_compiles([[
#include <cstddef>
#include <cstdint>
extern "C" int LLVMFuzzerTestOneInput(const uint8_t*, size_t) { return 0; }
]] CAIRN_HAVE_LIBFUZZER)
unset(CMAKE_REQUIRED_FLAGS)
unset(CMAKE_REQUIRED_LINK_OPTIONS)
if(NOT CAIRN_HAVE_LIBFUZZER)
  message(FATAL_ERROR
    "CAIRN_BUILD_FUZZERS: ${CMAKE_CXX_COMPILER} cannot link with -fsanitize=fuzzer,address,undefined "
    "(Debian: apt-get install libclang-rt-14-dev).")
endif()

# The code under test is in the library's modules; instrument them from here so that the normal
# build is untouched.
foreach(module ${CAIRN_MODULE_TARGETS})
  target_compile_options(${module} PRIVATE ${CAIRN_FUZZ_LIBRARY_FLAGS})
endforeach()

foreach(fuzzer g2o_reader_fuzzer toro_reader_fuzzer graph_checks_fuzzer tum_reader_fuzzer
               candidate_reader_fuzzer)
  add_executable(${fuzzer} ${fuzzer}.cc)
  target_link_libraries(${fuzzer} PRIVATE cairn::cairn glog::glog)
  target_compile_options(${fuzzer} PRIVATE ${CAIRN_FUZZ_EXECUTABLE_FLAGS})
  target_link_options(${fuzzer} PRIVATE ${CAIRN_FUZZ_EXECUTABLE_FLAGS})
endforeach()
