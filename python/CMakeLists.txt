# The Python module `cairn` (pybind11): the package directory build/python/cairn/ holds the
# compiled extension _cairn and the pure-Python files of python/cairn/, so that
# PYTHONPATH=build/python makes `import cairn` work without installing. `cmake --install` puts
# the same package into the prefix (see "Install" below).
find_package(Python3 3.8 REQUIRED COMPONENTS Interpreter Development.Module)
find_package(pybind11 2.6 CONFIG REQUIRED)

# Whether the interpreter imports `module`.
function(cairn_python_has module result)
  execute_process(COMMAND "${Python3_EXECUTABLE}" -c "import ${module}"
                  RESULT_VARIABLE missing OUTPUT_QUIET ERROR_QUIET)
  if(missing)
    set(${result} FALSE PARENT_SCOPE)
  else()
    set(${result} TRUE PARENT_SCOPE)
  endif()
endfunction()
# The module needs numpy at run time: ON requires it, AUTO builds nothing without it.
cairn_python_has(numpy has_numpy)
if(NOT has_numpy AND CAIRN_BUILD_PYTHON STREQUAL "ON")
  message(FATAL_ERROR "${Python3_EXECUTABLE} has no numpy (apt-get install python3-numpy, or "
                      "-DPython3_EXECUTABLE=/usr/bin/python3)")
elseif(NOT has_numpy)
  message(STATUS "cairn: Python module not built (${Python3_EXECUTABLE} has no numpy; "
                 "-DPython3_EXECUTABLE=/usr/bin/python3 picks Debian's)")
  return()
endif()

set(CAIRN_PYTHON_PACKAGE_DIR "${PROJECT_BINARY_DIR}/python/cairn")

pybind11_add_module(cairn_python MODULE NO_EXTRAS
  src/module.cc
  src/errors.cc
  src/registry.cc
  src/numpy_io.cc
  src/bind_graph.cc
  src/bind_io.cc
  src/bind_optimize.cc
  src/bind_covariance.cc
  src/bind_incremental.cc
  src/bind_closure_gate.cc
  src/bind_hierarchy.cc
  src/bind_analysis.cc
  src/bind_simulation.cc
  src/bind_evaluation.cc)
find_package(nlohmann_json 3 REQUIRED)  # fields.h
target_link_libraries(cairn_python PRIVATE cairn::cairn nlohmann_json::nlohmann_json)
target_compile_options(cairn_python PRIVATE -Wall -Wextra)
set_target_properties(cairn_python PROPERTIES OUTPUT_NAME _cairn
  LIBRARY_OUTPUT_DIRECTORY "${CAIRN_PYTHON_PACKAGE_DIR}")

# The pure-Python part of the package, copied next to the extension at build time.
set(CAIRN_PYTHON_FILES __init__.py _cairn.pyi py.typed)
foreach(file ${CAIRN_PYTHON_FILES})
  add_custom_command(TARGET cairn_python POST_BUILD
    COMMAND ${CMAKE_COMMAND} -E copy_if_different
            "${CMAKE_CURRENT_SOURCE_DIR}/cairn/${file}" "${CAIRN_PYTHON_PACKAGE_DIR}/${file}")
endforeach()

# Install: the package goes to <prefix>/<dir>/cairn and finds libcairn_*.so in <prefix>/lib
# through a relative RPATH. <dir> is CAIRN_PYTHON_INSTALL_DIR, or when that is empty the directory
# below CMAKE_INSTALL_PREFIX (as configured) that the interpreter already searches (Debian,
# /usr/local: lib/python3.X/dist-packages), else lib/python3.X/site-packages (the user site for
# a prefix of ~/.local; elsewhere set PYTHONPATH). The choice is kept in the cache entry
# CAIRN_PYTHON_INSTALLED_DIR for scripts.
set(CAIRN_PYTHON_INSTALL_DIR "" CACHE STRING
    "Where cmake --install puts the Python package, relative to the prefix (empty: chosen)")
if(IS_ABSOLUTE "${CAIRN_PYTHON_INSTALL_DIR}")
  message(FATAL_ERROR "CAIRN_PYTHON_INSTALL_DIR must be relative to the install prefix, got "
                      "${CAIRN_PYTHON_INSTALL_DIR}")
endif()
if(CAIRN_PYTHON_INSTALL_DIR STREQUAL "")
  execute_process(
    COMMAND "${Python3_EXECUTABLE}" "${CMAKE_CURRENT_SOURCE_DIR}/tools/install_dir.py"
            "${CMAKE_INSTALL_PREFIX}"
    OUTPUT_VARIABLE python_install_dir OUTPUT_STRIP_TRAILING_WHITESPACE COMMAND_ERROR_IS_FATAL ANY)
else()
  set(python_install_dir "${CAIRN_PYTHON_INSTALL_DIR}")
endif()
set(CAIRN_PYTHON_INSTALLED_DIR "${python_install_dir}" CACHE INTERNAL
    "Where cmake --install puts the Python package, relative to the prefix")
file(RELATIVE_PATH python_to_lib "/${python_install_dir}/cairn" "/${CMAKE_INSTALL_LIBDIR}")
set_target_properties(cairn_python PROPERTIES INSTALL_RPATH "$ORIGIN/${python_to_lib}")
install(TARGETS cairn_python LIBRARY DESTINATION "${python_install_dir}/cairn")
list(TRANSFORM CAIRN_PYTHON_FILES PREPEND "${CMAKE_CURRENT_SOURCE_DIR}/cairn/")
install(FILES ${CAIRN_PYTHON_FILES} DESTINATION "${python_install_dir}/cairn")

# pytest, from CTest (so from the README's test command and CI). CAIRN_BUILD_PYTHON=ON requires
# pytest in the interpreter; AUTO leaves the tests out of an interpreter without it, saying so.
set(cairn_python_tests ${CAIRN_BUILD_TESTS})
if(CAIRN_BUILD_TESTS)
  cairn_python_has(pytest has_pytest)
  if(NOT has_pytest AND CAIRN_BUILD_PYTHON STREQUAL "ON")
    message(FATAL_ERROR "${Python3_EXECUTABLE} has no pytest for the Python tests (apt-get "
                        "install python3-pytest, or -DPython3_EXECUTABLE=/usr/bin/python3)")
  elseif(NOT has_pytest)
    message(STATUS "cairn: Python tests not registered (${Python3_EXECUTABLE} has no pytest)")
    set(cairn_python_tests FALSE)
  endif()
endif()
if(cairn_python_tests)
  set(python_test_environment
    "PYTHONPATH=${PROJECT_BINARY_DIR}/python"
    "CAIRN_SOURCE_DIR=${PROJECT_SOURCE_DIR}"
    "CAIRN_BINARY_DIR=${PROJECT_BINARY_DIR}"
    "CAIRN_DATA_DIR=${CAIRN_DATA_DIR}"
    "MPLBACKEND=Agg")
  add_test(NAME python_tests
    COMMAND "${Python3_EXECUTABLE}" -m pytest -q -p no:cacheprovider "${CMAKE_CURRENT_SOURCE_DIR}/tests")
  set_tests_properties(python_tests PROPERTIES ENVIRONMENT "${python_test_environment}")
endif()
