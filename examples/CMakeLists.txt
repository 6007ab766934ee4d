add_subdirectory(custom_factor)
add_subdirectory(range_beacon)

# cairn_add_tool(<name> [<sources>...]): the installed command-line tool <name> from
# tools/<name>.cc and <sources>, on cairn::cli and the whole library.
function(cairn_add_tool name)
  add_executable(${name} tools/${name}.cc ${ARGN})
  target_link_libraries(${name} PRIVATE cairn::cli cairn::cairn)
  target_compile_options(${name} PRIVATE -Wall -Wextra)
  install(TARGETS ${name} RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
endfunction()

cairn_add_tool(cairn_optimize)
# --hierarchy_levels: each level of the HOG-Man hierarchy in its own colour.
cairn_add_tool(cairn_plot tools/hierarchy_plot.cc)
cairn_add_tool(cairn_evaluate)
cairn_add_tool(cairn_simulate)
cairn_add_tool(cairn_analyze)
