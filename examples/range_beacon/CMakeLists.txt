# A custom variable type and a factor on it (radio beacons and a robot's ranges to them), built
# as a library (cairn_range_beacon, what tests/examples/ test) and as a plugin for
# cairn_optimize --plugins=range_beacon_plugin.so; beacon_walk.g2o is a graph that needs them.

add_library(cairn_range_beacon STATIC range_beacon.cc)
target_include_directories(cairn_range_beacon PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(cairn_range_beacon PUBLIC cairn::core)
target_compile_options(cairn_range_beacon PRIVATE -Wall -Wextra)

# The generator of beacon_walk.g2o (make_beacon_walk > beacon_walk.g2o); standalone, not installed.
add_executable(make_beacon_walk make_beacon_walk.cc)
target_compile_options(make_beacon_walk PRIVATE -Wall -Wextra)

# As examples/custom_factor's plugin: hidden visibility, linked to the shared cairn_core.
if(CAIRN_SHARED_LIBS)
  add_library(range_beacon_plugin MODULE range_beacon_plugin.cc range_beacon.cc)
  target_link_libraries(range_beacon_plugin PRIVATE cairn::core)
  set_target_properties(range_beacon_plugin PROPERTIES PREFIX "" CXX_VISIBILITY_PRESET hidden
                        VISIBILITY_INLINES_HIDDEN ON)
  target_compile_options(range_beacon_plugin PRIVATE -Wall -Wextra)
endif()
