# A custom factor (the planar-motion constraint of a ground vehicle) built both ways:
#   planar_motion_example   registers it in code next to the built-ins, optimizes planar_loop.g2o
#   planar_motion_plugin.so the same factor as a plugin for cairn_optimize --plugins=...
# cairn_planar_motion (the factor, static) is also what tests/examples/ test.
cairn_add_example_factor(planar_motion planar_motion.cc)

add_executable(planar_motion_example planar_motion_example.cc)
target_link_libraries(planar_motion_example PRIVATE cairn_planar_motion cairn::cairn)
target_compile_definitions(planar_motion_example PRIVATE
  "CAIRN_PLANAR_LOOP_FILE=\"${CMAKE_CURRENT_SOURCE_DIR}/planar_loop.g2o\"")
target_compile_options(planar_motion_example PRIVATE -Wall -Wextra)
