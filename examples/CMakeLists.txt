# cairn_add_example_factor(<name> <sources>...): an example's own types built twice: the static
# library cairn_<name> (what its example program and tests/examples/ link) and, with shared
# libraries, the plugin <name>_plugin.so from <name>_plugin.cc and the same sources, for
# cairn_optimize --plugins=... The plugin compiles the types itself with hidden visibility, so it
# exports only the entry point (CAIRN_FACTOR_PLUGIN marks it visible) and its own symbols never
# clash with a host's. It links the shared cairn_core: the loading program's copy, not one of its
# own (a static tool exports its cairn, which the plugin's calls bind to first).
function(cairn_add_example_factor name)
  add_library(cairn_${name} STATIC ${ARGN})
  target_include_directories(cairn_${name} PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(cairn_${name} PUBLIC cairn::core)
  target_compile_options(cairn_${name} PRIVATE -Wall -Wextra)
  if(CAIRN_SHARED_LIBS)
    add_library(${name}_plugin MODULE ${name}_plugin.cc ${ARGN})
    target_link_libraries(${name}_plugin PRIVATE cairn::core)
    set_target_properties(${name}_plugin PROPERTIES PREFIX "" CXX_VISIBILITY_PRESET hidden
                          VISIBILITY_INLINES_HIDDEN ON)
    target_compile_options(${name}_plugin PRIVATE -Wall -Wextra)
  endif()
endfunction()

add_subdirectory(custom_factor)
add_subdirectory(range_beacon)

# cairn_add_tool(<name> [<sources>...]): the installed command-line tool <name> from
# tools/<name>.cc and <sources>, on cairn::cli and the whole library.
function(cairn_add_tool name)
  add_executable(${name} tools/${name}.cc ${ARGN})
  cairn_link_executable(${name} cairn::cli cairn::cairn)
  target_compile_options(${name} PRIVATE -Wall -Wextra)
  install(TARGETS ${name} RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
endfunction()

cairn_add_tool(cairn_optimize)
# --hierarchy_levels: each level of the HOG-Man hierarchy in its own colour.
cairn_add_tool(cairn_plot tools/hierarchy_plot.cc)
cairn_add_tool(cairn_evaluate)
cairn_add_tool(cairn_simulate)
cairn_add_tool(cairn_analyze)
