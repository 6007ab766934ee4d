# GoogleTest suite, one executable per module (tests/<module> -> cairn_<module>_tests, linked to
# that module and the ones below it), plus tests/examples -> cairn_examples_tests. Tests that read the public datasets look for
# them in CAIRN_DATA_DIR and GTEST_SKIP() when a file is missing; they never copy them.
find_package(GTest REQUIRED)
include(GoogleTest)

set(CAIRN_DATA_DIR "${PROJECT_SOURCE_DIR}/../shared/datasets" CACHE PATH
    "Directory holding the public pose-graph datasets read by the dataset tests")

function(cairn_add_test_module target directory)
  file(GLOB sources CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/${directory}/*_test.cc")
  add_executable(${target} ${sources})
  target_include_directories(${target} PRIVATE "${CMAKE_CURRENT_SOURCE_DIR}")
  # gmock: ceres/manifold_test_utils.h is written with gmock matchers. ARGN: the modules tested.
  target_link_libraries(${target} PRIVATE ${ARGN} GTest::gmock GTest::gtest_main)
  target_compile_definitions(${target} PRIVATE "CAIRN_DATA_DIR=\"${CAIRN_DATA_DIR}\""
                             "CAIRN_TEST_GRAPHS_DIR=\"${CMAKE_CURRENT_SOURCE_DIR}/graphs\"")
  target_compile_options(${target} PRIVATE -Wall -Wextra)
  gtest_discover_tests(${target} DISCOVERY_TIMEOUT 120)
endfunction()

# Each module's tests link that module and, where they need them, modules below it (the order of
# docs/architecture.md's table), never one above. The core's build their graphs over test-only
# types (tests/core/core_test_util.h), not the built-in ones, and the factors' check chi2 with the
# factors' own costs (testing::CostChi2): solving graphs of the built-ins end to end is in the
# solvers' tests (tests/solvers/builtin_factors_optimize_test.cc). The helpers that need more than
# core are in their own headers (tests/builtin_test_util.h, the built-in factors;
# tests/simulation_test_util.h, simulated worlds, which the tests of solvers, analysis and
# hierarchy run on: toolkit is below them).
cairn_add_test_module(cairn_core_tests core cairn::core)
target_compile_definitions(cairn_core_tests PRIVATE
                           "CAIRN_PACKAGE_XML=\"${PROJECT_SOURCE_DIR}/package.xml\"")
cairn_add_test_module(cairn_factors_tests factors cairn::factors)
cairn_add_test_module(cairn_toolkit_tests toolkit cairn::toolkit)
cairn_add_test_module(cairn_solvers_tests solvers cairn::solvers cairn::toolkit)
cairn_add_test_module(cairn_analysis_tests analysis cairn::analysis cairn::toolkit)
cairn_add_test_module(cairn_hierarchy_tests hierarchy cairn::hierarchy cairn::toolkit)
# The hierarchy's private headers (local_solver.h) for its solver's unit test.
target_include_directories(cairn_hierarchy_tests PRIVATE "${PROJECT_SOURCE_DIR}/hierarchy/src")

# The generator of tests/graphs/landmarks_se3.g2o (make_landmarks_se3 > landmarks_se3.g2o);
# standalone, not installed.
add_executable(make_landmarks_se3 graphs/make_landmarks_se3.cc)
target_link_libraries(make_landmarks_se3 PRIVATE Eigen3::Eigen)
target_include_directories(make_landmarks_se3 PRIVATE "${PROJECT_SOURCE_DIR}/cli/include")  # header-only
target_compile_options(make_landmarks_se3 PRIVATE -Wall -Wextra)

# The executables' support library (cli/), built with the examples or the benchmarks.
if(TARGET cairn_cli)
  cairn_add_test_module(cairn_cli_tests cli cairn::cli)
endif()

# Factor plugins need the shared libraries: tests/plugins/ builds the loader's test plugins, and
# the tests that dlopen them (or the example's) depend on them so they exist when tests run.
if(CAIRN_SHARED_LIBS)
  add_subdirectory(plugins)
  foreach(plugin_tests cairn_core_tests cairn_factors_tests cairn_solvers_tests)
    add_dependencies(${plugin_tests} cairn_test_plugins)
    target_compile_definitions(${plugin_tests} PRIVATE
                               "CAIRN_TEST_PLUGIN_DIR=\"$<TARGET_FILE_DIR:good_plugin>\"")
  endforeach()
endif()
# The custom factor of examples/custom_factor, in code and as a plugin.
if(CAIRN_BUILD_EXAMPLES)
  cairn_add_test_module(cairn_examples_tests examples cairn::cairn)
  target_link_libraries(cairn_examples_tests PRIVATE cairn_planar_motion cairn_range_beacon)
  target_compile_definitions(cairn_examples_tests PRIVATE
    "CAIRN_PLANAR_LOOP_FILE=\"${PROJECT_SOURCE_DIR}/examples/custom_factor/planar_loop.g2o\""
    "CAIRN_BEACON_WALK_FILE=\"${PROJECT_SOURCE_DIR}/examples/range_beacon/beacon_walk.g2o\"")
  if(TARGET planar_motion_plugin)
    add_dependencies(cairn_examples_tests planar_motion_plugin)
    target_compile_definitions(cairn_examples_tests PRIVATE
                               "CAIRN_PLANAR_MOTION_PLUGIN=\"$<TARGET_FILE:planar_motion_plugin>\"")
  endif()
  if(TARGET range_beacon_plugin)
    add_dependencies(cairn_examples_tests range_beacon_plugin)
    target_compile_definitions(cairn_examples_tests PRIVATE
                               "CAIRN_RANGE_BEACON_PLUGIN=\"$<TARGET_FILE:range_beacon_plugin>\"")
  endif()
endif()

# The command-line tools, run as a user runs them: one pipeline through all of them, and bad
# input to each (exit code non-zero, a message naming the problem).
if(CAIRN_BUILD_EXAMPLES)
  set(tools_dir "${CMAKE_CURRENT_SOURCE_DIR}/tools")
  add_test(NAME ToolPipeline.SimulateOptimizeEvaluatePlot
           COMMAND "${tools_dir}/tool_pipeline.sh" "$<TARGET_FILE_DIR:cairn_simulate>"
                   "${CMAKE_CURRENT_BINARY_DIR}/tool_pipeline")
  add_test(NAME ToolPipeline.OptimizeCovariances
           COMMAND "${tools_dir}/optimize_covariances.sh" "$<TARGET_FILE_DIR:cairn_simulate>"
                   "${CMAKE_CURRENT_BINARY_DIR}/optimize_covariances")
  add_test(NAME ToolPipeline.OptimizeTrajectoriesAndNoConvergence
           COMMAND "${tools_dir}/optimize_outputs.sh" "$<TARGET_FILE_DIR:cairn_simulate>"
                   "${CMAKE_CURRENT_BINARY_DIR}/optimize_outputs")
  add_test(NAME ToolPipeline.OutputsAllOrNone
           COMMAND "${tools_dir}/outputs_all_or_none.sh" "$<TARGET_FILE_DIR:cairn_simulate>"
                   "${CMAKE_CURRENT_BINARY_DIR}/outputs_all_or_none")
  add_test(NAME ToolPipeline.BigIdOutputs
           COMMAND "${tools_dir}/big_id_outputs.sh" "$<TARGET_FILE_DIR:cairn_simulate>"
                   "${CMAKE_CURRENT_BINARY_DIR}/big_id_outputs")
  add_test(NAME ToolPipeline.OptimizeRobustAuto
           COMMAND "${tools_dir}/optimize_robust_auto.sh" "$<TARGET_FILE_DIR:cairn_simulate>"
                   "${CMAKE_CURRENT_BINARY_DIR}/optimize_robust_auto")
  add_test(NAME ToolPipeline.AnalyzeJson
           COMMAND "${tools_dir}/analyze_json.sh" "$<TARGET_FILE_DIR:cairn_analyze>"
                   "${CMAKE_CURRENT_BINARY_DIR}/analyze_json")
  # Under a `ulimit -v` address-space limit: not in a sanitizer build, whose shadow memory alone
  # reserves terabytes of address space.
  if(NOT CAIRN_SANITIZE)
    add_test(NAME ToolBounds.QuadraticInputsInBoundedMemory
             COMMAND "${tools_dir}/bounded_inputs.sh" "$<TARGET_FILE_DIR:cairn_analyze>"
                     "${CMAKE_CURRENT_BINARY_DIR}/bounded_inputs")
  endif()
  # --version and --help of every executable that starts through cairn::cli::Start.
  set(cli_executables cairn_optimize cairn_plot cairn_evaluate cairn_simulate cairn_analyze)
  if(CAIRN_BUILD_BENCHMARKS)
    list(APPEND cli_executables cairn_bench_batch cairn_bench_init cairn_bench_priors
         cairn_bench_scale cairn_bench_robust cairn_bench_analysis cairn_bench_online
         cairn_bench_consistency cairn_bench_cycle cairn_bench_bounds)
  endif()
  list(TRANSFORM cli_executables REPLACE "(.+)" "$<TARGET_FILE:\\1>" OUTPUT_VARIABLE cli_files)
  add_test(NAME ToolConventions.HelpAndVersion
           COMMAND "${tools_dir}/help_version.sh" "${PROJECT_VERSION}" ${cli_files})
  # The Google Benchmark executable takes Google Benchmark's flags, and --version.
  if(TARGET cairn_micro_factors)
    add_test(NAME ToolConventions.MicroFactorsVersion COMMAND cairn_micro_factors --version)
    string(REPLACE "." "\\." version_pattern "${PROJECT_VERSION}")
    set_tests_properties(ToolConventions.MicroFactorsVersion PROPERTIES
                         PASS_REGULAR_EXPRESSION "^cairn_micro_factors ${version_pattern}\n$")
  endif()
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
  cairn_add_tool_failure_test(OptimizeBadCovariancePair "'3-250' is not a pair i:j" cairn_optimize
                              --input=${two_poses} --covariances=c.json --covariance_pairs=3-250)
  cairn_add_tool_failure_test(OptimizePairsWithoutCovariances "--covariance_pairs needs --covariances"
                              cairn_optimize --input=${two_poses} --covariance_pairs=0:1)
  set(twice "${CMAKE_CURRENT_BINARY_DIR}/twice.out")
  cairn_add_tool_failure_test(OptimizeTwoOutputsOnOneFile "--output and --summary_json name the same file"
                              cairn_optimize --input=${two_poses} --output=${twice} --summary_json=${twice})
  # A graph whose TUM timestamps would collide is refused before anything is written (the
  # graph's own --output included: the run fails after reading, before solving).
  set(big_ids "${CMAKE_CURRENT_SOURCE_DIR}/tools/big_ids.g2o")
  cairn_add_tool_failure_test(OptimizeTumWithIdsBeyondExactDoubles
                              "--output_tum: vertex id 4611686018427387911 is beyond 2\\^53"
                              cairn_optimize --input=${big_ids} --output_tum=${CMAKE_CURRENT_BINARY_DIR}/big_ids.tum)
  # An output into a missing folder is refused before the graph (the first output) is written.
  cairn_add_tool_failure_test(OptimizeSummaryIntoMissingFolder
                              "--summary_json=.*/no_such_folder/s.json: folder .* does not exist"
                              cairn_optimize --input=${two_poses} --output=${CMAKE_CURRENT_BINARY_DIR}/not_written.g2o
                              --summary_json=${CMAKE_CURRENT_BINARY_DIR}/no_such_folder/s.json)
  cairn_add_tool_failure_test(OptimizeCovarianceOfAnAbsentVertex
                              "--covariance_vertices: the graph has no vertex 17"
                              cairn_optimize --input=${two_poses} --output=${CMAKE_CURRENT_BINARY_DIR}/not_written.g2o
                              --covariances=${CMAKE_CURRENT_BINARY_DIR}/c.json --covariance_vertices=0,17)
  # An output naming an input is refused (a copy in the build tree: a regression would destroy
  # it, not the committed file).
  configure_file(tools/two_poses.g2o ${CMAKE_CURRENT_BINARY_DIR}/own_input.g2o COPYONLY)
  set(own_input "${CMAKE_CURRENT_BINARY_DIR}/own_input.g2o")
  cairn_add_tool_failure_test(PlotOutputIsItsInput "--output and --input name the same file"
                              cairn_plot --input=${own_input} --output=${own_input})
  cairn_add_tool_failure_test(OptimizeSummaryIsItsInput "--summary_json and --input name the same file"
                              cairn_optimize --input=${own_input} --summary_json=${own_input})
  cairn_add_tool_failure_test(OptimizeTumAndKittiOnOneFile "--output_tum and --output_kitti name the same file"
                              cairn_optimize --input=${two_poses} --output_tum=${twice} --output_kitti=${twice})
  cairn_add_tool_failure_test(SimulateGroundTruthOnTheOutput "--output and --groundtruth name the same file"
                              cairn_simulate --output=${twice} --groundtruth=${twice})
  cairn_add_tool_failure_test(EvaluateTwoOutputsOnOneFile "--json and --write_aligned name the same file"
                              cairn_evaluate --estimate=${two_poses} --groundtruth=${two_poses}
                              --json=${twice} --write_aligned=${twice})
  cairn_add_tool_failure_test(OptimizeUnknownOrdering "unknown ordering 'nesdis'" cairn_optimize
                              --input=${two_poses} --ordering=nesdis)
  cairn_add_tool_failure_test(OptimizeUnknownInit "unknown initial guess 'odometry'" cairn_optimize
                              --input=${two_poses} --init=odometry)
  cairn_add_tool_failure_test(OptimizeUnknownCycleMethod "unknown cycle method 'newton'" cairn_optimize
                              --solver=cycle --cycle_method=newton --input=${two_poses})
  cairn_add_tool_failure_test(OptimizeUnknownCycleBasis "unknown cycle basis 'minimum'" cairn_optimize
                              --solver=cycle --cycle_basis=minimum --input=${two_poses})
  cairn_add_tool_failure_test(SimulateUnknownWorld "unknown world 'moon'" cairn_simulate --world=moon
                              --output=${CMAKE_CURRENT_BINARY_DIR}/moon.g2o)
  cairn_add_tool_failure_test(SimulateTooFewPoses "2 to [0-9]+ poses, got 1" cairn_simulate --poses=1
                              --output=${CMAKE_CURRENT_BINARY_DIR}/one.g2o)
  # Flags used only after reading are checked before it: the missing file is not reached.
  cairn_add_tool_failure_test(EvaluateUnknownMatchBeforeReading "unknown --match 'nearest'"
                              cairn_evaluate --estimate=${missing} --groundtruth=${two_poses}
                              --match=nearest)
  cairn_add_tool_failure_test(EvaluateBadTimeDifferenceBeforeReading
                              "--max_time_difference must be finite and >= 0" cairn_evaluate
                              --estimate=${missing} --groundtruth=${two_poses} --max_time_difference=-1)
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
  cairn_add_tool_failure_test(AnalyzeMissingFile "no_such_file.g2o: cannot open" cairn_analyze
                              --input=${missing})
  cairn_add_tool_failure_test(AnalyzeTooManyAnchors "cannot choose 5 anchors: the graph has 2 vertices"
                              cairn_analyze --input=${two_poses} --anchors=5)
  cairn_add_tool_failure_test(AnalyzeMissingCandidates "no_such_file.g2o: cannot open" cairn_analyze
                              --input=${two_poses} --candidates=${missing})
  # A landmark graph: optimized and written; what only makes sense for poses says so.
  set(landmarks "${CMAKE_CURRENT_SOURCE_DIR}/graphs/landmarks_se2.g2o")
  add_test(NAME ToolLandmarks.Optimize
           COMMAND cairn_optimize --input=${landmarks} --output=${CMAKE_CURRENT_BINARY_DIR}/landmarks.g2o)
  set_tests_properties(ToolLandmarks.Optimize PROPERTIES PASS_REGULAR_EXPRESSION "termination +CONVERGENCE")
  cairn_add_tool_failure_test(OptimizeLandmarksChordal
                              "chordal initialization needs pose vertices .*vertex 100 is VERTEX_XY"
                              cairn_optimize --input=${landmarks} --init=chordal)
  cairn_add_tool_failure_test(AnalyzeLandmarks "graph-structure analysis needs pose vertices" cairn_analyze
                              --input=${landmarks})
  cairn_add_tool_failure_test(AnalyzeChordalWithoutOptimize "--chordal needs --optimize" cairn_analyze
                              --input=${two_poses} --chordal)
  cairn_add_tool_failure_test(AnalyzeCandidateUnknownVertex "far_candidate.g2o:3: EDGE_SE2 refers to missing vertex 7"
                              cairn_analyze --input=${two_poses} --candidates=${CMAKE_CURRENT_SOURCE_DIR}/tools/far_candidate.g2o)
  # The hierarchy: cairn_optimize --solver=hierarchical, cairn_bench_online, cairn_plot's levels.
  if(CAIRN_BUILD_BENCHMARKS)
    add_test(NAME ToolHierarchy.OptimizeBenchPlot
             COMMAND "${tools_dir}/hierarchy_tools.sh" "$<TARGET_FILE_DIR:cairn_simulate>"
                     "$<TARGET_FILE_DIR:cairn_bench_online>" "${CMAKE_CURRENT_BINARY_DIR}/hierarchy_tools")
    cairn_add_tool_failure_test(BenchOnlineMissingFile "no_such_file.g2o: cannot open" cairn_bench_online
                                --input=${missing} --baseline=false)
    cairn_add_tool_failure_test(BenchOnlineNoInput "--input is required" cairn_bench_online)
  endif()
  cairn_add_tool_failure_test(OptimizeRobustAutoSolver "--robust=auto runs its own solves"
                              cairn_optimize --input=${two_poses} --robust=auto --solver=gn)
  cairn_add_tool_failure_test(OptimizeRejectInconsistentRobust "--reject_inconsistent takes no --robust"
                              cairn_optimize --input=${two_poses} --reject_inconsistent --robust=cauchy)
  cairn_add_tool_failure_test(OptimizeHierarchicalRobust "--solver=hierarchical does not take --robust"
                              cairn_optimize --input=${two_poses} --solver=hierarchical --robust=huber)
  cairn_add_tool_failure_test(PlotHierarchyOneLevel "--hierarchy_levels: must be 0 or at least 2" cairn_plot
                              --input=${two_poses} --hierarchy_levels=1
                              --output=${CMAKE_CURRENT_BINARY_DIR}/one_level.svg)
endif()

# cairn_optimize --plugins=... as the README runs it: the example plugin flattens the example
# loop (and the same file without it stays off the floor), and each way loading can fail.
if(CAIRN_BUILD_EXAMPLES AND CAIRN_SHARED_LIBS)
  set(planar_loop "${PROJECT_SOURCE_DIR}/examples/custom_factor/planar_loop.g2o")
  set(planar_plugin "$<TARGET_FILE:planar_motion_plugin>")
  add_test(NAME ToolPlugin.OptimizePlanarLoop
           COMMAND "${tools_dir}/optimize_with_plugin.sh" "$<TARGET_FILE:cairn_optimize>"
                   "${planar_plugin}" "${planar_loop}" "${CMAKE_CURRENT_BINARY_DIR}/optimize_with_plugin")
  add_test(NAME Example.CustomFactorInCode COMMAND planar_motion_example "${planar_loop}")
  set_tests_properties(Example.CustomFactorInCode PROPERTIES
                       PASS_REGULAR_EXPRESSION "max \\|z\\| +0\\.3[0-9]* m -> 0\\.00[0-9]* m")
  cairn_add_tool_failure_test(OptimizeMissingPlugin "no_such_plugin.so: cannot open plugin: .*No such file"
                              cairn_optimize --plugins=${CMAKE_CURRENT_BINARY_DIR}/no_such_plugin.so
                              --input=${planar_loop})
  cairn_add_tool_failure_test(OptimizeNotAPlugin "no entry point 'cairn_factor_plugin'" cairn_optimize
                              --plugins=$<TARGET_FILE:no_entry_point_plugin> --input=${planar_loop})
  cairn_add_tool_failure_test(OptimizePluginTwice "tag 'EDGE_SE3_PLANAR' is already registered"
                              cairn_optimize --plugins=${planar_plugin},${planar_plugin}
                              --input=${planar_loop})
  cairn_add_tool_failure_test(OptimizeWithoutPlugin "planar_loop.g2o:[0-9]+: EDGE_SE3_PLANAR: unknown tag"
                              cairn_optimize --input=${planar_loop})
  # A plugin's variable type: beacon_walk.g2o's VERTEX_BEACON lines need range_beacon_plugin.so.
  set(beacon_walk "${PROJECT_SOURCE_DIR}/examples/range_beacon/beacon_walk.g2o")
  add_test(NAME ToolPlugin.OptimizeBeaconWalk
           COMMAND cairn_optimize --plugins=$<TARGET_FILE:range_beacon_plugin> --input=${beacon_walk}
                   --output=${CMAKE_CURRENT_BINARY_DIR}/beacon_walk_optimized.g2o)
  set_tests_properties(ToolPlugin.OptimizeBeaconWalk PROPERTIES
                       PASS_REGULAR_EXPRESSION "termination +CONVERGENCE")
  cairn_add_tool_failure_test(OptimizeBeaconsWithoutPlugin "beacon_walk.g2o:[0-9]+: VERTEX_BEACON: unknown tag"
                              cairn_optimize --input=${beacon_walk})
endif()
