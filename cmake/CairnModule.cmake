# cairn_add_module(<name> SOURCES ... [DEPENDS <module targets or packages>...]
#                  [PRIVATE_DEPENDS ...])
# One library module of cairn: target cairn_<name> (alias cairn::<name>, exported as
# cairn::<name>), its public headers under <name>/include/cairn/<name>/, its private headers
# next to its sources. DEPENDS are public (its headers include theirs); glog is private to
# every module. The modules and their arrows are listed in docs/architecture.md. With
# CAIRN_STATIC_TWINS, also cairn_<name>_static (cmake/CairnStaticExecutables.cmake).
function(cairn_add_module name)
  cmake_parse_arguments(ARG "" "" "SOURCES;DEPENDS;PRIVATE_DEPENDS" ${ARGN})
  set(target cairn_${name})
  add_library(${target} ${CAIRN_LIBRARY_TYPE} ${ARG_SOURCES})
  add_library(cairn::${name} ALIAS ${target})
  set_target_properties(${target} PROPERTIES EXPORT_NAME ${name} OUTPUT_NAME ${target}
    VERSION ${PROJECT_VERSION} SOVERSION ${PROJECT_VERSION_MAJOR}.${PROJECT_VERSION_MINOR})
  target_include_directories(${target} PUBLIC
    $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
    $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
  target_link_libraries(${target} PUBLIC ${ARG_DEPENDS} PRIVATE glog::glog ${ARG_PRIVATE_DEPENDS})
  target_compile_options(${target} PRIVATE -Wall -Wextra)
  if(CAIRN_STATIC_TWINS)  # cmake/CairnStaticExecutables.cmake: what the static tools link
    add_library(${target}_static STATIC $<TARGET_OBJECTS:${target}>)
    target_include_directories(${target}_static INTERFACE
                               $<TARGET_PROPERTY:${target},INTERFACE_INCLUDE_DIRECTORIES>)
    foreach(dependency IN LISTS ARG_DEPENDS)
      _cairn_static_counterpart(counterpart "${dependency}")
      target_link_libraries(${target}_static PUBLIC ${counterpart})
    endforeach()
    foreach(dependency IN LISTS ARG_PRIVATE_DEPENDS)
      _cairn_static_counterpart(counterpart "${dependency}")
      target_link_libraries(${target}_static PRIVATE ${counterpart})
    endforeach()
    target_link_libraries(${target}_static PRIVATE glog::glog)
    set_property(GLOBAL APPEND PROPERTY CAIRN_STATIC_TWIN_TARGETS ${target}_static)
  endif()
  set_property(GLOBAL APPEND PROPERTY CAIRN_MODULE_TARGETS ${target})
  set_property(GLOBAL APPEND PROPERTY CAIRN_MODULE_INCLUDE_DIRS ${CMAKE_CURRENT_SOURCE_DIR}/include/)
endfunction()
