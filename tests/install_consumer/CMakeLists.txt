# A minimal project that uses an installed cairn the way an embedding application does. It is not
# part of the main build; .ci/run installs cairn to a temporary prefix and builds this against it:
#
#   cmake --install build --prefix /tmp/cairn-prefix
#   cmake -S tests/install_consumer -B /tmp/consumer -DCMAKE_PREFIX_PATH=/tmp/cairn-prefix
#   cmake --build /tmp/consumer && /tmp/consumer/cairn_install_consumer
cmake_minimum_required(VERSION 3.20)
project(cairn_install_consumer LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)

find_package(cairn REQUIRED)

add_executable(cairn_install_consumer main.cc)
target_link_libraries(cairn_install_consumer PRIVATE cairn::cairn)
