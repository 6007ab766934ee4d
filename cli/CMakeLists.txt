# What cairn's executables (examples/tools, benchmarks) share around their main(): start-up,
# --help and --version, failure exit, flag values, the factor registry, the dataset loop, JSON output, Markdown table
# heads, timers and peak memory. A static library of the build tree: not installed, not part of
# the cairn::cairn umbrella.
find_package(nlohmann_json 3 REQUIRED)
# OpenMP only to keep CHOLMOD's team serial in the executables (openmp_serial.h).
find_package(OpenMP REQUIRED COMPONENTS CXX)

add_library(cairn_cli STATIC
  src/startup.cc
  src/help.cc
  src/openmp_serial.cc
  src/malloc_tuning.cc
  src/failure.cc
  src/list_flags.cc
  src/output_paths.cc
  src/factors.cc
  src/datasets.cc
  src/json_output.cc
  src/markdown_table.cc
  src/timers.cc
  src/peak_memory.cc)
add_library(cairn::cli ALIAS cairn_cli)
target_include_directories(cairn_cli PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
# gflags and glog are public: an executable on cairn_cli defines its flags and logs with them.
target_link_libraries(cairn_cli PUBLIC nlohmann_json::nlohmann_json gflags glog::glog)
cairn_link_cairn(cairn_cli PUBLIC cairn::factors)
# dladdr (help.cc) is in CMAKE_DL_LIBS.
target_link_libraries(cairn_cli PRIVATE OpenMP::OpenMP_CXX ${CMAKE_DL_LIBS})
target_compile_options(cairn_cli PRIVATE -Wall -Wextra)
