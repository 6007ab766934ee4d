// A working plugin with two factor types, TEST_PLUGIN_A and TEST_PLUGIN_B: a unary SE2 factor
// whose residual is sqrt(information) * (x - m), m the one measurement value.
#include "test_plugin.h"

namespace {

cairn::FactorType XType(const char* tag) {
  return cairn_test_plugins::FirstValueFactorType<3>("test_x", tag, cairn::kVertexSE2Tag);
}

cairn::Status RegisterTestFactors(cairn::FactorRegistry* registry) {
  CAIRN_RETURN_IF_ERROR(registry->Register(XType("TEST_PLUGIN_A")));
  return registry->Register(XType("TEST_PLUGIN_B"));
}

}  // namespace

CAIRN_FACTOR_PLUGIN("good", RegisterTestFactors)
