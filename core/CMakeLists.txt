# The model (vertices, factors, the factor registry and plugins, the pose graph), pose algebra,
# Status, and graph files (g2o, TORO). Variable and factor types arrive through the registry
# (docs/architecture.md).
cairn_add_module(core
  SOURCES
    src/status.cc
    src/vertex.cc
    src/variable_type.cc
    src/factor.cc
    src/pose.cc
    src/manifolds.cc
    src/information.cc
    src/robust_kernel.cc
    src/factor_registry.cc
    src/factor_plugin.cc
    src/shared_object_check.cc
    src/pose_graph.cc
    src/spanning_tree.cc
    src/text_fields.cc
    src/atomic_file.cc
    src/graph_io.cc
    src/parsed_graph.cc
    src/g2o_io.cc
    src/toro_io.cc
    src/version.cc
  # CMAKE_DL_LIBS: dlopen for factor plugins (factor_plugin.cc).
  DEPENDS Ceres::ceres Eigen3::Eigen
  PRIVATE_DEPENDS ${CMAKE_DL_LIBS})
# cairn/version.h: generated from the project's VERSION into the build tree, installed with the
# module headers.
configure_file(version.h.in ${CMAKE_CURRENT_BINARY_DIR}/include/cairn/version.h @ONLY)
target_include_directories(cairn_core PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_BINARY_DIR}/include>)
set_property(GLOBAL APPEND PROPERTY CAIRN_MODULE_INCLUDE_DIRS ${CMAKE_CURRENT_BINARY_DIR}/include/)
