# Embedding cairn: a separate project that uses an installed cairn through find_package, the
# way an application does. It is not part of cairn's build; .ci/run installs cairn to a
# temporary prefix and builds and runs this against it:
#
#   cmake --install build --prefix /tmp/cairn-prefix
#   cmake -S examples/embed -B /tmp/embed -DCMAKE_PREFIX_PATH=/tmp/cairn-prefix
#   cmake --build /tmp/embed && /tmp/embed/cairn_embed
#
# -Dcairn_DIR=<cairn's build dir> instead uses a build tree, uninstalled.
#
# Besides the built-in factors it uses a custom one, the planar-motion factor of
# examples/custom_factor, compiled into the program like any of the application's own sources.
cmake_minimum_required(VERSION 3.20)
project(cairn_embed LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)

# The components are cairn's modules (cairn::core ... cairn::hierarchy); each named one must exist.
set(CAIRN_EMBED_COMPONENTS core factors solvers analysis toolkit hierarchy
    CACHE STRING "the cairn components find_package requires")
find_package(cairn 0.1 REQUIRED COMPONENTS ${CAIRN_EMBED_COMPONENTS})

set(custom_factor_dir "${CMAKE_CURRENT_SOURCE_DIR}/../custom_factor")
add_executable(cairn_embed main.cc "${custom_factor_dir}/planar_motion.cc")
target_include_directories(cairn_embed PRIVATE "${custom_factor_dir}")
target_link_libraries(cairn_embed PRIVATE cairn::cairn)
target_compile_options(cairn_embed PRIVATE -Wall -Wextra)
