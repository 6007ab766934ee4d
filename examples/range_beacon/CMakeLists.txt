# A custom variable type and a factor on it (radio beacons and a robot's ranges to them), built
# as a library (cairn_range_beacon, what tests/examples/ test) and as a plugin for
# cairn_optimize --plugins=range_beacon_plugin.so; beacon_walk.g2o is a graph that needs them.
cairn_add_example_factor(range_beacon range_beacon.cc)

# The generator of beacon_walk.g2o (make_beacon_walk > beacon_walk.g2o); standalone, not installed.
add_executable(make_beacon_walk make_beacon_walk.cc)
target_include_directories(make_beacon_walk PRIVATE "${PROJECT_SOURCE_DIR}/cli/include")  # header-only
target_compile_options(make_beacon_walk PRIVATE -Wall -Wextra)
