// A working plugin with a variable type and a factor on it: VERTEX_TEST_X, one value x (a 1D
// variable, Euclidean), and TEST_X_PRIOR "id m" + 1 information entry, an absolute prior with
// residual sqrt(information) * (x - m). With CAIRN_TEST_CLASH_WITH_BUILTIN it also registers a
// variable tagged VERTEX_XY, which a registry with the built-ins already has: loading it there
// must register nothing.
#include "test_plugin.h"

namespace {

cairn::VariableType XVariable(const char* tag) {
  return cairn::EuclideanVariableType("test_x", tag, 1);
}

cairn::FactorType XPrior() {
  cairn::FactorType type =
      cairn_test_plugins::FirstValueFactorType<1>("test_x_prior", "TEST_X_PRIOR", "VERTEX_TEST_X");
  type.is_absolute = true;
  return type;
}

cairn::Status RegisterTestVariable(cairn::FactorRegistry* registry) {
  CAIRN_RETURN_IF_ERROR(registry->Register(XVariable("VERTEX_TEST_X")));
#ifdef CAIRN_TEST_CLASH_WITH_BUILTIN
  CAIRN_RETURN_IF_ERROR(registry->Register(XVariable("VERTEX_XY")));
#endif
  return registry->Register(XPrior());
}

}  // namespace

CAIRN_FACTOR_PLUGIN("variable", RegisterTestVariable)
