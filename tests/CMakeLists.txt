# GoogleTest suite, one executable per module (tests/core -> cairn_core_tests, tests/factors ->
# cairn_factors_tests) to keep the build small. Tests that read the public datasets look for
# them in CAIRN_DATA_DIR and GTEST_SKIP() when a file is missing; they never copy them.
find_package(GTest REQUIRED)
include(GoogleTest)

set(CAIRN_DATA_DIR "${PROJECT_SOURCE_DIR}/../shared/datasets" CACHE PATH
    "Directory holding the public pose-graph datasets read by the dataset tests")

function(cairn_add_test_module target directory)
  file(GLOB sources CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/${directory}/*_test.cc")
  add_executable(${target} ${sources})
  target_include_directories(${target} PRIVATE "${CMAKE_CURRENT_SOURCE_DIR}")
  # gmock: ceres/manifold_test_utils.h is written with gmock matchers.
  target_link_libraries(${target} PRIVATE cairn::core cairn::factors GTest::gmock GTest::gtest_main)
  target_compile_definitions(${target} PRIVATE "CAIRN_DATA_DIR=\"${CAIRN_DATA_DIR}\"")
  target_compile_options(${target} PRIVATE -Wall -Wextra)
  gtest_discover_tests(${target} DISCOVERY_TIMEOUT 120)
endfunction()

cairn_add_test_module(cairn_core_tests core)
cairn_add_test_module(cairn_factors_tests factors)
