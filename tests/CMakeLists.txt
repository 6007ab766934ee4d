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

# The command-line tools, run as a user runs them: one pipeline through all of them, and bad
# input to each (exit code non-zero, a message naming the problem).
if(CAIRN_BUILD_EXAMPLES)
  set(tools_dir "${CMAKE_CURRENT_SOURCE_DIR}/tools")
  add_test(NAME ToolPipeline.SimulateOptimizeEvaluatePlot
           COMMAND "${tools_dir}/tool_pipeline.sh" "$<TARGET_FILE_DIR:cairn_simulate>"
                   "${CMAKE_CURRENT_BINARY_DIR}/tool_pipeline")
  function(cairn_add_tool_failure_test name pattern tool)
    add_test(NAME ToolBadInput.${name}
             COMMAND "${tools_dir}/expect_failure.sh" "${pattern}" "$<TARGET_FILE:${tool}>" ${ARGN})
  endfunction()
  set(missing "${CMAKE_CURRENT_BINARY_DIR}/no_such_file.g2o")
  set(empty "${CMAKE_CURRENT_SOURCE_DIR}/tools/empty.tum")
  set(two_poses "${CMAKE_CURRENT_SOURCE_DIR}/tools/two_poses.g2o")
  set(other_ids "${CMAKE_CURRENT_SOURCE_DIR}/tools/other_ids.g2o")
  cairn_add_tool_failure_test(OptimizeMissingFile "no_such_file.g2o: cannot open" cairn_optimize
                              --input=${missing})
  cairn_add_tool_failure_test(SimulateUnknownWorld "unknown world 'moon'" cairn_simulate --world=moon
                              --output=${CMAKE_CURRENT_BINARY_DIR}/moon.g2o)
  cairn_add_tool_failure_test(SimulateTooFewPoses "2 to [0-9]+ poses, got 1" cairn_simulate --poses=1
                              --output=${CMAKE_CURRENT_BINARY_DIR}/one.g2o)
  cairn_add_tool_failure_test(EvaluateMissingFile "no_such_file.g2o: cannot open" cairn_evaluate
                              --estimate=${missing} --groundtruth=${two_poses})
  cairn_add_tool_failure_test(EvaluateEmptyTrajectory "empty.tum: no poses" cairn_evaluate
                              --estimate=${empty} --groundtruth=${two_poses})
  cairn_add_tool_failure_test(EvaluateMismatchedIds "no id is shared" cairn_evaluate
                              --estimate=${other_ids} --groundtruth=${two_poses})
  cairn_add_tool_failure_test(EvaluateTooFewPoses "at least 3 matched poses, got 2" cairn_evaluate
                              --estimate=${two_poses} --groundtruth=${two_poses})
  cairn_add_tool_failure_test(PlotMissingFile "no_such_file.g2o: cannot open" cairn_plot
                              --input=${missing} --output=${CMAKE_CURRENT_BINARY_DIR}/missing.svg)
  cairn_add_tool_failure_test(PlotEmptyGroundTruth "empty.tum: no poses" cairn_plot
                              --input=${two_poses} --groundtruth=${empty}
                              --output=${CMAKE_CURRENT_BINARY_DIR}/empty.svg)
endif()
