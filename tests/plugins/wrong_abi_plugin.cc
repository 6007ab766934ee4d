// A plugin "built against other cairn headers", with its entry point written out by hand:
// CAIRN_TEST_NEWER_ABI_VERSION gives a newer ABI version, CAIRN_TEST_OTHER_HEADERS the right
// version but a FactorType of another size, CAIRN_TEST_OTHER_VARIABLE_HEADERS a VariableType of
// another size. Its register function must never be called.
#include <cstdlib>

#include "cairn/core/factor_plugin.h"

namespace {

cairn::Status MustNotRun(cairn::FactorRegistry*) { std::abort(); }

}  // namespace

extern "C" __attribute__((visibility("default"))) const cairn::FactorPluginInfo*
cairn_factor_plugin() {
  static const cairn::FactorPluginInfo info = [] {
    cairn::FactorPluginInfo wrong = cairn::internal::MakeFactorPluginInfo("wrong_abi", MustNotRun);
#ifdef CAIRN_TEST_NEWER_ABI_VERSION
    wrong.abi_version += 1;
#endif
#ifdef CAIRN_TEST_OTHER_HEADERS
    wrong.factor_type_size += 8;
#endif
#ifdef CAIRN_TEST_OTHER_VARIABLE_HEADERS
    wrong.variable_type_size += 8;
#endif
    return wrong;
  }();
  return &info;
}
