# Benchmarks: whole problems on the public datasets (cairn_bench_batch --data_dir=...) and
# per-edge factor costs (cairn_micro_factors). Sources include "benchmarks/..." from the root.

# The plain Ceres yardstick (Ceres' examples/slam style, g2o's error), shared by both.
add_library(cairn_ceres_baseline STATIC ceres_baseline.cc)
target_include_directories(cairn_ceres_baseline PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(cairn_ceres_baseline PUBLIC cairn::solvers Ceres::ceres Eigen3::Eigen)
target_compile_options(cairn_ceres_baseline PRIVATE -Wall -Wextra)

add_executable(cairn_bench_batch cairn_bench_batch.cc batch_row.cc dataset_files.cc peak_memory.cc)
target_link_libraries(cairn_bench_batch PRIVATE cairn_ceres_baseline cairn::cairn gflags glog::glog)
target_compile_options(cairn_bench_batch PRIVATE -Wall -Wextra)

# Initial guesses (file / spanning tree / chordal) on simulated graphs of growing rotation noise.
add_executable(cairn_bench_init cairn_bench_init.cc peak_memory.cc)
target_include_directories(cairn_bench_init PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(cairn_bench_init PRIVATE cairn::cairn gflags glog::glog)
target_compile_options(cairn_bench_init PRIVATE -Wall -Wextra)

# Absolute position priors on a loop-free simulated corridor: ATE with and without them.
add_executable(cairn_bench_priors cairn_bench_priors.cc peak_memory.cc)
target_include_directories(cairn_bench_priors PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(cairn_bench_priors PRIVATE cairn::cairn gflags glog::glog)
target_compile_options(cairn_bench_priors PRIVATE -Wall -Wextra)

# Robust kernels against planted wrong loop closures on the datasets.
add_executable(cairn_bench_robust cairn_bench_robust.cc dataset_files.cc peak_memory.cc)
target_include_directories(cairn_bench_robust PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(cairn_bench_robust PRIVATE cairn::cairn gflags glog::glog)
target_compile_options(cairn_bench_robust PRIVATE -Wall -Wextra)

find_package(benchmark QUIET)
if(benchmark_FOUND)
  add_executable(cairn_micro_factors cairn_micro_factors.cc)
  target_link_libraries(cairn_micro_factors PRIVATE cairn_ceres_baseline cairn::factors
                        benchmark::benchmark)
  target_compile_options(cairn_micro_factors PRIVATE -Wall -Wextra)
else()
  message(STATUS "Google Benchmark not found: cairn_micro_factors is not built")
endif()

# Graph-structure analysis: D-/T-optimality on the datasets, anchor selection, information gain.
add_executable(cairn_bench_analysis cairn_bench_analysis.cc dataset_files.cc peak_memory.cc)
target_include_directories(cairn_bench_analysis PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(cairn_bench_analysis PRIVATE cairn::cairn gflags glog::glog)
target_compile_options(cairn_bench_analysis PRIVATE -Wall -Wextra)
# Online mapping (HOG-Man's Table II): a dataset replayed in id order through the hierarchy,
# per-step times, chi2 against the batch optimum, and a full re-optimization baseline.
add_executable(cairn_bench_online cairn_bench_online.cc online_replay.cc hierarchy_mapper.cc peak_memory.cc)
target_include_directories(cairn_bench_online PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(cairn_bench_online PRIVATE cairn::cairn Ceres::ceres gflags glog::glog)
target_compile_options(cairn_bench_online PRIVATE -Wall -Wextra)

# Coarse vs full marginals of the hierarchy's nodes (HOG-Man's Table I).
add_executable(cairn_bench_consistency cairn_bench_consistency.cc dataset_files.cc peak_memory.cc)
target_include_directories(cairn_bench_consistency PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(cairn_bench_consistency PRIVATE cairn::cairn gflags glog::glog)
target_compile_options(cairn_bench_consistency PRIVATE -Wall -Wextra)

# Cycle space (Kelly & Unnikrishnan) vs vertex space on the datasets, simulated few-loop graphs and
# a scaling series.
add_executable(cairn_bench_cycle cairn_bench_cycle.cc dataset_files.cc peak_memory.cc)
target_include_directories(cairn_bench_cycle PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(cairn_bench_cycle PRIVATE cairn::cairn gflags glog::glog)
target_compile_options(cairn_bench_cycle PRIVATE -Wall -Wextra)
