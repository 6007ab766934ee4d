# Static executables. A cairn tool linked to the shared libraries loads 30 shared objects before
# main() (5 of cairn's modules; CHOLMOD, AMD, CAMD, COLAMD, CCOLAMD, SuiteSparse_config,
# CXSparse, METIS, LAPACK, BLAS, f77blas, ATLAS, gfortran, quadmath; glog, gflags, ...), and on a
# small graph loading them is most of the run (docs/benchmarks.md, "Start-up of the
# executables"). With CAIRN_STATIC_EXECUTABLES the command-line tools and benchmarks link
# instead:
#   - each module's static twin cairn_<module>_static: an archive of the shared library's own
#     objects (nothing is compiled twice; not installed or exported), and
#   - the target cairn_static_numerics: the static archives of Ceres (already one in Debian),
#     SuiteSparse, CXSparse and the LAPACK/BLAS that Ceres was built against (Debian's
#     libsuitesparse-dev, liblapack-dev, libatlas-base-dev ship them). Debian's SuiteSparse
#     archives link into an executable but not into a shared library (libcholmod.a's
#     references to SuiteSparse_config are not position-independent), so the library itself,
#     the Python module, the tests and plugins stay on the shared libraries.
# glog, gflags, gfortran and METIS stay shared (METIS has no archive; a second glog would
# register its flags twice when a plugin brings the shared one along).
# A static tool exports its symbols (ENABLE_EXPORTS), so a factor plugin's calls into cairn, and
# those of the libcairn_core.so it links, bind to the tool's copy of every function the tool
# contains (the executable comes first in the dynamic linker's global scope); cairn keeps no
# mutable global state that two copies could split.
#
# cairn_find_static_numerics(): defines cairn_static_numerics and sets CAIRN_STATIC_TWINS in the
#   caller's scope when the archives exist and a program on them links (checked with
#   try_compile); otherwise says why and leaves the executables on the shared libraries.
# cairn_link_cairn(<target> <PUBLIC|PRIVATE|INTERFACE> <dependencies>...): links <target>, a
#   library that both shared and static consumers use, to cairn modules (cairn::<module>) and the
#   numerical packages (Ceres::ceres, CHOLMOD::CHOLMOD) so that each consumer gets its own kind:
#   the static twin when the executable being linked is a static tool.
# cairn_link_executable(<target> <dependencies>...): links a tool or benchmark to the cairn
#   modules and numerical packages it names (and anything else, as given): statically when
#   CAIRN_STATIC_TWINS is set.

# The static counterpart of one dependency, or the dependency itself when it has none.
function(_cairn_static_counterpart out dependency)
  set(${out} "${dependency}" PARENT_SCOPE)
  if(dependency STREQUAL "cairn::cairn")
    set(${out} cairn_static_umbrella PARENT_SCOPE)
  elseif(dependency STREQUAL "Ceres::ceres" OR dependency STREQUAL "CHOLMOD::CHOLMOD")
    set(${out} cairn_static_numerics PARENT_SCOPE)
  elseif(dependency MATCHES "^cairn::(.+)$")
    set(module "${CMAKE_MATCH_1}")
    get_property(modules GLOBAL PROPERTY CAIRN_MODULE_TARGETS)
    if(TARGET cairn_${module}_static)
      set(${out} cairn_${module}_static PARENT_SCOPE)
    elseif("cairn_${module}" IN_LIST modules)
      # Its shared library, and cairn_core's, would join a static tool beside the twins: two
      # copies of cairn.
      message(FATAL_ERROR "cairn: ${dependency} has no static twin")
    endif()
  endif()
endfunction()

function(cairn_find_static_numerics)
  set(CAIRN_STATIC_TWINS OFF PARENT_SCOPE)
  get_target_property(ceres_type Ceres::ceres TYPE)
  if(NOT ceres_type STREQUAL "STATIC_LIBRARY")
    message(STATUS "cairn: executables on shared libraries (Ceres is a ${ceres_type})")
    return()
  endif()
  # The LAPACK/BLAS libraries Ceres links, as absolute paths of shared libraries.
  get_target_property(ceres_links Ceres::ceres INTERFACE_LINK_LIBRARIES)
  set(blas_lapack "")
  foreach(item IN LISTS ceres_links)
    if(item MATCHES "^/.*/lib(lapack|blas|f77blas|atlas|openblas)\\.so$")
      list(APPEND blas_lapack "${item}")
    endif()
  endforeach()
  if(blas_lapack MATCHES "/libatlas\\.so")
    get_filename_component(atlas_dir "${CHOLMOD_LIBRARY}" DIRECTORY)
    list(APPEND blas_lapack "${atlas_dir}/libcblas.so")  # ATLAS's LAPACK calls its CBLAS
  endif()
  set(archives "")
  foreach(name ceres spqr cholmod amd camd ccolamd colamd suitesparseconfig cxsparse)
    find_library(CAIRN_STATIC_${name} NAMES lib${name}.a)
    if(NOT CAIRN_STATIC_${name})
      message(STATUS "cairn: executables on shared libraries (no lib${name}.a)")
      return()
    endif()
    list(APPEND archives "${CAIRN_STATIC_${name}}")
  endforeach()
  set(group "")
  foreach(shared IN LISTS blas_lapack)
    string(REGEX REPLACE "\\.so$" ".a" archive "${shared}")
    if(NOT EXISTS "${archive}")
      message(STATUS "cairn: executables on shared libraries (no ${archive})")
      return()
    endif()
    list(APPEND group "${archive}")
  endforeach()
  # Debian's CHOLMOD partitions with METIS (libmetis5 ships no libmetis.so link).
  find_library(CAIRN_METIS_LIBRARY NAMES metis libmetis.so.5)
  find_package(OpenMP REQUIRED COMPONENTS CXX)  # CHOLMOD's parallel loops
  # LAPACK, BLAS and ATLAS call each other: one group, searched until nothing new resolves.
  set(items ${archives} -Wl,--start-group ${group} -Wl,--end-group gfortran)
  if(CAIRN_METIS_LIBRARY)
    list(APPEND items "${CAIRN_METIS_LIBRARY}")
  endif()
  list(APPEND items ${OpenMP_CXX_LIBRARIES} ${CMAKE_DL_LIBS} rt)

  set(probe_dir "${CMAKE_BINARY_DIR}/CMakeFiles/cairn_static_numerics")
  file(WRITE "${probe_dir}/probe.cc" [=[
#include <cholmod.h>
#include <ceres/ceres.h>
extern "C" void dpotrf_(const char*, const int*, double*, const int*, int*);
int main(int argc, char**) {
  if (argc > 1000) {  // links every piece, runs none
    cholmod_common common;
    cholmod_start(&common);
    cholmod_analyze(nullptr, &common);
    int n = 1, info = 0;
    double a = 1.0;
    dpotrf_("L", &n, &a, &n, &info);
    ceres::Problem problem;
    ceres::Solver::Summary summary;
    ceres::Solve(ceres::Solver::Options(), &problem, &summary);
  }
  return 0;
}
]=])
  get_target_property(ceres_includes Ceres::ceres INTERFACE_INCLUDE_DIRECTORIES)
  try_compile(CAIRN_STATIC_NUMERICS_LINK "${probe_dir}/build" SOURCES "${probe_dir}/probe.cc"
    CMAKE_FLAGS "-DINCLUDE_DIRECTORIES=${ceres_includes};${CHOLMOD_INCLUDE_DIR}"
    LINK_LIBRARIES ${items} glog::glog gflags Threads::Threads Eigen3::Eigen
    CXX_STANDARD 17
    OUTPUT_VARIABLE probe_output)
  if(NOT CAIRN_STATIC_NUMERICS_LINK)
    file(WRITE "${probe_dir}/link.log" "${probe_output}")
    message(STATUS "cairn: executables on shared libraries (the static archives do not link: "
                   "${probe_dir}/link.log)")
    return()
  endif()

  add_library(cairn_static_numerics INTERFACE)
  target_include_directories(cairn_static_numerics SYSTEM INTERFACE ${ceres_includes}
                             "${CHOLMOD_INCLUDE_DIR}")
  target_link_libraries(cairn_static_numerics INTERFACE ${items} glog::glog gflags
                        Threads::Threads Eigen3::Eigen)
  message(STATUS "cairn: executables link cairn and its numerical libraries statically")
  set(CAIRN_STATIC_TWINS ON PARENT_SCOPE)
endfunction()

function(cairn_link_cairn target scope)
  foreach(dependency IN LISTS ARGN)
    set(counterpart "${dependency}")
    if(CAIRN_STATIC_TWINS)
      _cairn_static_counterpart(counterpart "${dependency}")
    endif()
    if(NOT counterpart STREQUAL dependency)
      # Linked as the consumer decides; compiled with the dependency's usage requirements (the
      # same for both kinds). Naming the shared library in the target's own link libraries
      # would put its directory in every consumer's RUNPATH.
      target_link_libraries(${target} INTERFACE
        "$<IF:$<BOOL:$<TARGET_PROPERTY:CAIRN_STATIC_TOOL>>,${counterpart},${dependency}>")
      foreach(requirement INCLUDE_DIRECTORIES COMPILE_DEFINITIONS COMPILE_OPTIONS)
        set_property(TARGET ${target} APPEND PROPERTY ${requirement}
                     "$<TARGET_PROPERTY:${dependency},INTERFACE_${requirement}>")
      endforeach()
      target_compile_features(${target} PRIVATE cxx_std_17)
    else()
      target_link_libraries(${target} ${scope} ${dependency})
    endif()
  endforeach()
endfunction()

function(cairn_link_executable target)
  if(NOT CAIRN_STATIC_TWINS)
    target_link_libraries(${target} PRIVATE ${ARGN})
    return()
  endif()
  # No install RPATH: the tool loads none of cairn's libraries, and CMake's build placeholder
  # for a longer install RPATH (":::") would make the dynamic linker search the working
  # directory for every library.
  set_target_properties(${target} PROPERTIES CAIRN_STATIC_TOOL ON ENABLE_EXPORTS ON
                        INSTALL_RPATH "")
  foreach(dependency IN LISTS ARGN)
    _cairn_static_counterpart(counterpart "${dependency}")
    target_link_libraries(${target} PRIVATE ${counterpart})
  endforeach()
endfunction()
