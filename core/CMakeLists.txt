add_library(cairn_core ${CAIRN_LIBRARY_TYPE}
  src/status.cc
  src/vertex.cc
  src/factor.cc
  src/pose.cc
  src/manifolds.cc
  src/information.cc
  src/factor_registry.cc
  src/factor_plugin.cc
  src/pose_graph.cc
  src/text_fields.cc
  src/graph_io.cc
  src/parsed_graph.cc
  src/g2o_io.cc
  src/toro_io.cc
  src/spanning_tree.cc
  src/cycle_basis.cc
  src/prior_alignment.cc
  src/chordal_initialization.cc
  src/graph_problem.cc
  src/optimizer.cc
  src/simulation.cc
  src/simulated_worlds.cc
  src/outliers.cc
  src/json_writer.cc
  src/atomic_file.cc
  src/openmp_thread_limit.cc
  src/svg_plot.cc
  src/graph_plot.cc
  src/trajectory.cc
  src/trajectory_evaluation.cc
  src/robust_kernel.cc
  src/covariance.cc
  src/covariance_io.cc
  src/edge_weights.cc
  src/weighted_laplacian.cc
  src/sparse_cholesky.cc
  src/tree_connectivity.cc
  src/fisher_information.cc
  src/anchor_selection.cc
  src/information_gain.cc
)
add_library(cairn::core ALIAS cairn_core)
set_target_properties(cairn_core PROPERTIES EXPORT_NAME core OUTPUT_NAME cairn_core
  VERSION ${PROJECT_VERSION} SOVERSION ${PROJECT_VERSION_MAJOR}.${PROJECT_VERSION_MINOR})
target_include_directories(cairn_core PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
# CMAKE_DL_LIBS: dlopen for factor plugins (factor_plugin.cc).
target_link_libraries(cairn_core PUBLIC Ceres::ceres Eigen3::Eigen PRIVATE glog::glog ${CMAKE_DL_LIBS})
target_compile_options(cairn_core PRIVATE -Wall -Wextra)
