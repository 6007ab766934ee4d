# Tiny factor plugins for tests/core/factor_plugin_test.cc and tests/factors/factor_plugin_test.cc
# (the fixture both share: plugin_test_util.h): two that work (factors; a variable type and a
# factor on it) and one per way a plugin can be wrong. Built like a user's plugin (MODULE, linked
# to the shared cairn_core, hidden visibility), into this directory: the tests find them by
# CAIRN_TEST_PLUGIN_DIR.
add_custom_target(cairn_test_plugins)
function(cairn_add_test_plugin name source)
  add_library(${name} MODULE ${source})
  target_link_libraries(${name} PRIVATE cairn::core)
  target_compile_definitions(${name} PRIVATE ${ARGN})
  target_compile_options(${name} PRIVATE -Wall -Wextra)
  set_target_properties(${name} PROPERTIES PREFIX "" CXX_VISIBILITY_PRESET hidden
                        VISIBILITY_INLINES_HIDDEN ON)
  add_dependencies(cairn_test_plugins ${name})
endfunction()

cairn_add_test_plugin(good_plugin good_plugin.cc)
cairn_add_test_plugin(variable_plugin variable_plugin.cc)
cairn_add_test_plugin(clashing_variable_plugin variable_plugin.cc CAIRN_TEST_CLASH_WITH_BUILTIN)
cairn_add_test_plugin(clashing_plugin clashing_plugin.cc)
cairn_add_test_plugin(failing_plugin failing_plugin.cc)
cairn_add_test_plugin(throwing_plugin throwing_plugin.cc)
cairn_add_test_plugin(empty_plugin empty_plugin.cc)
cairn_add_test_plugin(no_entry_point_plugin no_entry_point_plugin.cc)
cairn_add_test_plugin(newer_abi_plugin wrong_abi_plugin.cc CAIRN_TEST_NEWER_ABI_VERSION)
cairn_add_test_plugin(other_headers_plugin wrong_abi_plugin.cc CAIRN_TEST_OTHER_HEADERS)
cairn_add_test_plugin(other_variable_headers_plugin wrong_abi_plugin.cc CAIRN_TEST_OTHER_VARIABLE_HEADERS)
