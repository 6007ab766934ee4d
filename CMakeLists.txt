cmake_minimum_required(VERSION 3.20)
project(cairn VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
# Release unless told otherwise; as a subproject the including project's build type stands.
if(CMAKE_SOURCE_DIR STREQUAL PROJECT_SOURCE_DIR AND NOT CMAKE_BUILD_TYPE AND
   NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

# Added with add_subdirectory (not the top-level project), cairn builds only its library by
# default: no tests, examples, benchmarks or Python module in the including project's build.
if(CMAKE_SOURCE_DIR STREQUAL PROJECT_SOURCE_DIR)
  set(CAIRN_TOP_LEVEL ON)
  set(cairn_python_default AUTO)
else()
  set(CAIRN_TOP_LEVEL OFF)
  set(cairn_python_default OFF)
endif()
option(CAIRN_BUILD_TESTS "Build the GoogleTest suite" ${CAIRN_TOP_LEVEL})
option(CAIRN_BUILD_EXAMPLES "Build the example programs and command-line tools" ${CAIRN_TOP_LEVEL})
option(CAIRN_BUILD_BENCHMARKS "Build the benchmark executables" ${CAIRN_TOP_LEVEL})
# The Python module (python/, pybind11): AUTO builds it when pybind11 and Python's development
# files are found, ON requires them. Never with CAIRN_SANITIZE or CAIRN_BUILD_FUZZERS (an
# instrumented extension does not load into the uninstrumented interpreter).
set(CAIRN_BUILD_PYTHON ${cairn_python_default} CACHE STRING
    "Build the Python module into build/python (AUTO, ON, OFF)")
set_property(CACHE CAIRN_BUILD_PYTHON PROPERTY STRINGS AUTO ON OFF)
option(CAIRN_BUILD_FUZZERS "Build libFuzzer targets (needs clang)" OFF)
option(CAIRN_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
# Shared by default: a factor plugin (a dlopen'ed .so, see cairn/core/factor_plugin.h) has to call
# into the same cairn code as the program that loads it, which only shared libraries give. The
# code is the same either way (everything is -fPIC, above); only calls into cairn go through the
# PLT, which measured no slower (docs/benchmarks.md, "Shared libraries"). OFF: static libraries
# and no plugins (the plugin example and the plugin tests are not built).
option(CAIRN_SHARED_LIBS "Build cairn's modules as shared libraries (needed for factor plugins)" ON)
if(CAIRN_SHARED_LIBS)
  set(CAIRN_LIBRARY_TYPE SHARED)
else()
  set(CAIRN_LIBRARY_TYPE STATIC)
endif()

if(CAIRN_SANITIZE)
  # Eigen decides EIGEN_MALLOC_ALREADY_ALIGNED from the allocator; under ASan it flips to 0 in
  # our code while the uninstrumented libceres was built with 1, so Eigen objects allocated in
  # one and freed in the other corrupt the heap. Pin it to the system libraries' value.
  add_compile_definitions(EIGEN_MALLOC_ALREADY_ALIGNED=1)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(Ceres 2.1 REQUIRED)
find_package(glog REQUIRED)
find_package(gflags REQUIRED)
list(APPEND CMAKE_MODULE_PATH ${CMAKE_CURRENT_SOURCE_DIR}/cmake)
find_package(CHOLMOD REQUIRED)  # cmake/FindCHOLMOD.cmake: orderings and covariances

include(GNUInstallDirs)
set(CAIRN_INSTALL_CMAKEDIR ${CMAKE_INSTALL_LIBDIR}/cmake/cairn)
# Installed executables (bin/) and libraries (lib/) find libcairn_*.so relative to themselves, so
# an install prefix can be moved; the build tree uses CMake's absolute build RPATH.
if(NOT DEFINED CMAKE_INSTALL_RPATH)
  set(CMAKE_INSTALL_RPATH "$ORIGIN/../${CMAKE_INSTALL_LIBDIR};$ORIGIN")
endif()

# The command-line tools and benchmarks link cairn and its numerical libraries statically when
# the static archives are there (cmake/CairnStaticExecutables.cmake: start-up, and what it costs).
option(CAIRN_STATIC_EXECUTABLES "Link the tools and benchmarks statically (needs CAIRN_SHARED_LIBS)" ON)
include(cmake/CairnStaticExecutables.cmake)
set(CAIRN_STATIC_TWINS OFF)
if(CAIRN_STATIC_EXECUTABLES AND CAIRN_SHARED_LIBS AND (CAIRN_BUILD_EXAMPLES OR CAIRN_BUILD_BENCHMARKS))
  cairn_find_static_numerics()
elseif(CAIRN_STATIC_EXECUTABLES AND NOT CAIRN_SHARED_LIBS)
  message(STATUS "cairn: CAIRN_STATIC_EXECUTABLES needs CAIRN_SHARED_LIBS (the twins are archives "
                 "of the shared libraries' objects); the tools link the static modules")
endif()

# The library's modules, each below the ones it depends on (docs/architecture.md).
include(cmake/CairnModule.cmake)
add_subdirectory(core)
add_subdirectory(factors)
add_subdirectory(toolkit)
add_subdirectory(solvers)
add_subdirectory(analysis)
add_subdirectory(hierarchy)
get_property(CAIRN_MODULE_TARGETS GLOBAL PROPERTY CAIRN_MODULE_TARGETS)
get_property(CAIRN_MODULE_INCLUDE_DIRS GLOBAL PROPERTY CAIRN_MODULE_INCLUDE_DIRS)

# The umbrella: every module.
add_library(cairn INTERFACE)
add_library(cairn::cairn ALIAS cairn)
target_link_libraries(cairn INTERFACE ${CAIRN_MODULE_TARGETS})
set_target_properties(cairn PROPERTIES EXPORT_NAME cairn)
if(CAIRN_STATIC_TWINS)
  get_property(cairn_static_twins GLOBAL PROPERTY CAIRN_STATIC_TWIN_TARGETS)
  add_library(cairn_static_umbrella INTERFACE)
  target_link_libraries(cairn_static_umbrella INTERFACE ${cairn_static_twins})
endif()

# What the executables share around main() (cli/, target cairn::cli): not a module of the
# library, not installed.
if(CAIRN_BUILD_EXAMPLES OR CAIRN_BUILD_BENCHMARKS)
  add_subdirectory(cli)
endif()
if(CAIRN_BUILD_EXAMPLES)
  add_subdirectory(examples)
endif()
if(CAIRN_BUILD_BENCHMARKS)
  add_subdirectory(benchmarks)
endif()
if(CAIRN_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(CAIRN_BUILD_FUZZERS)
  add_subdirectory(tests/fuzz)
endif()
if(CAIRN_SANITIZE OR CAIRN_BUILD_FUZZERS OR CAIRN_BUILD_PYTHON STREQUAL "OFF")
  set(cairn_python_wanted FALSE)
elseif(CAIRN_BUILD_PYTHON STREQUAL "AUTO")
  find_package(Python3 3.8 QUIET COMPONENTS Interpreter Development.Module)
  find_package(pybind11 2.6 CONFIG QUIET)
  find_package(nlohmann_json 3 QUIET)
  if(pybind11_FOUND AND Python3_FOUND AND nlohmann_json_FOUND)
    set(cairn_python_wanted TRUE)  # python/ checks the interpreter's numpy and pytest
  else()
    set(cairn_python_wanted FALSE)
    message(STATUS "cairn: Python module not built (pybind11, Python's development files or "
                   "nlohmann-json not found; apt-get install pybind11-dev python3-dev "
                   "nlohmann-json3-dev)")
  endif()
else()
  set(cairn_python_wanted TRUE)
endif()
if(cairn_python_wanted)
  add_subdirectory(python)
endif()

install(TARGETS ${CAIRN_MODULE_TARGETS} cairn EXPORT cairnTargets
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(DIRECTORY ${CAIRN_MODULE_INCLUDE_DIRS} DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(EXPORT cairnTargets NAMESPACE cairn:: DESTINATION ${CAIRN_INSTALL_CMAKEDIR})
include(CMakePackageConfigHelpers)
configure_package_config_file(cmake/cairnConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/cairnConfig.cmake INSTALL_DESTINATION ${CAIRN_INSTALL_CMAKEDIR})
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/cairnConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/cairnConfig.cmake cmake/FindCHOLMOD.cmake
  ${CMAKE_CURRENT_BINARY_DIR}/cairnConfigVersion.cmake DESTINATION ${CAIRN_INSTALL_CMAKEDIR})
# The build tree is a package too: -Dcairn_DIR=<build dir> uses the libraries where they were
# built, with the same cairnConfig.cmake beside the exported targets.
export(EXPORT cairnTargets NAMESPACE cairn:: FILE ${CMAKE_CURRENT_BINARY_DIR}/cairnTargets.cmake)
configure_file(cmake/FindCHOLMOD.cmake ${CMAKE_CURRENT_BINARY_DIR}/FindCHOLMOD.cmake COPYONLY)
