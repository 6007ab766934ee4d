# A custom factor (the planar-motion constraint of a ground vehicle) built both ways:
#   planar_motion_example   registers it in code next to the built-ins, optimizes planar_loop.g2o
#   planar_motion_plugin.so the same factor as a plugin for cairn_optimize --plugins=...
# cairn_planar_motion (the factor, static) is also what tests/examples/ test.

add_library(cairn_planar_motion STATIC planar_motion.cc)
target_include_directories(cairn_planar_motion PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(cairn_planar_motion PUBLIC cairn::core)
target_compile_options(cairn_planar_motion PRIVATE -Wall -Wextra)

add_executable(planar_motion_example planar_motion_example.cc)
target_link_libraries(planar_motion_example PRIVATE cairn_planar_motion cairn::cairn)
target_compile_definitions(planar_motion_example PRIVATE
  "CAIRN_PLANAR_LOOP_FILE=\"${CMAKE_CURRENT_SOURCE_DIR}/planar_loop.g2o\"")
target_compile_options(planar_motion_example PRIVATE -Wall -Wextra)

# The plugin compiles the factor itself with hidden visibility, so it exports only the entry
# point (CAIRN_FACTOR_PLUGIN marks it visible) and its own symbols never clash with a host's.
# It links the shared cairn_core: the loading program's copy, not one of its own.
if(CAIRN_SHARED_LIBS)
  add_library(planar_motion_plugin MODULE planar_motion_plugin.cc planar_motion.cc)
  target_link_libraries(planar_motion_plugin PRIVATE cairn::core)
  set_target_properties(planar_motion_plugin PROPERTIES PREFIX "" CXX_VISIBILITY_PRESET hidden
                        VISIBILITY_INLINES_HIDDEN ON)
  target_compile_options(planar_motion_plugin PRIVATE -Wall -Wextra)
endif()
