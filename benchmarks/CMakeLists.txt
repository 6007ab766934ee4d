# Benchmarks: whole problems on the public datasets (cairn_bench_batch --data_dir=...) and
# per-edge factor costs (cairn_micro_factors). Sources include "benchmarks/..." from the root.

# The plain Ceres yardstick (Ceres' examples/slam style, g2o's error), shared by both.
add_library(cairn_ceres_baseline STATIC ceres_baseline.cc)
target_include_directories(cairn_ceres_baseline PUBLIC ${PROJECT_SOURCE_DIR})
cairn_link_cairn(cairn_ceres_baseline PUBLIC cairn::solvers Ceres::ceres Eigen3::Eigen)
target_compile_options(cairn_ceres_baseline PRIVATE -Wall -Wextra)

# What several benchmarks compute alike.
add_library(cairn_bench_common STATIC graph_ate.cc)
target_include_directories(cairn_bench_common PUBLIC ${PROJECT_SOURCE_DIR})
cairn_link_cairn(cairn_bench_common PUBLIC cairn::toolkit)
target_compile_options(cairn_bench_common PRIVATE -Wall -Wextra)

# cairn_add_benchmark(<name> <sources>... [LIBS <libraries>...]): the executable <name> from
# <name>.cc and <sources>, on cairn::cli, the benchmarks' common code and the whole library.
function(cairn_add_benchmark name)
  cmake_parse_arguments(ARG "" "" "LIBS" ${ARGN})
  add_executable(${name} ${name}.cc ${ARG_UNPARSED_ARGUMENTS})
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR})
  cairn_link_executable(${name} cairn::cli cairn_bench_common cairn::cairn ${ARG_LIBS})
  target_compile_options(${name} PRIVATE -Wall -Wextra)
endfunction()

cairn_add_benchmark(cairn_bench_batch batch_row.cc LIBS cairn_ceres_baseline)

# Initial guesses (file / spanning tree / chordal) on simulated graphs of growing rotation noise.
cairn_add_benchmark(cairn_bench_init)

# Absolute position priors on a loop-free simulated corridor: ATE with and without them.
cairn_add_benchmark(cairn_bench_priors)

# The batch solve's cost against size on simulated worlds, beside one reference factorization.
cairn_add_benchmark(cairn_bench_scale reference_factorization.cc LIBS CHOLMOD::CHOLMOD)
# The solvers' private CHOLMOD view of a matrix (cholmod_view.h), for the reference factorization.
target_include_directories(cairn_bench_scale PRIVATE "${PROJECT_SOURCE_DIR}/solvers/src")

# Robust kernels against planted wrong loop closures on the datasets.
cairn_add_benchmark(cairn_bench_robust online_replay.cc incremental_mapper.cc LIBS Ceres::ceres)

find_package(benchmark QUIET)
if(benchmark_FOUND)
  add_executable(cairn_micro_factors cairn_micro_factors.cc)
  cairn_link_executable(cairn_micro_factors cairn_ceres_baseline cairn::factors
                        benchmark::benchmark)
  target_compile_options(cairn_micro_factors PRIVATE -Wall -Wextra)
else()
  message(STATUS "Google Benchmark not found: cairn_micro_factors is not built")
endif()

# Graph-structure analysis: D-/T-optimality on the datasets, anchor selection, information gain.
cairn_add_benchmark(cairn_bench_analysis)

# Time and peak RSS against input size of anchors, candidate sets, evaluation and covariances.
cairn_add_benchmark(cairn_bench_bounds)

# Online mapping (HOG-Man's Table II): a dataset replayed in id order through the hierarchy,
# per-step times, chi2 against the batch optimum, and a full re-optimization baseline.
cairn_add_benchmark(cairn_bench_online online_replay.cc hierarchy_mapper.cc incremental_mapper.cc
  LIBS Ceres::ceres)

# Coarse vs full marginals of the hierarchy's nodes (HOG-Man's Table I).
cairn_add_benchmark(cairn_bench_consistency)

# Cycle space (Kelly & Unnikrishnan) vs vertex space on the datasets, simulated few-loop graphs and
# a scaling series.
cairn_add_benchmark(cairn_bench_cycle)
