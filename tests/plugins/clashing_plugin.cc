// A plugin registering a new tag and one that a registry with the built-ins already has
// (EDGE_SE2): loading it there must register neither.
#include "test_plugin.h"

namespace {

cairn::FactorType Type(const char* tag) {
  return cairn_test_plugins::ShapeOnly("clashing", tag,
                                       {cairn::kVertexSE2Tag, cairn::kVertexSE2Tag}, 3, 3);
}

cairn::Status RegisterClashing(cairn::FactorRegistry* registry) {
  CAIRN_RETURN_IF_ERROR(registry->Register(Type("TEST_PLUGIN_NEW")));
  return registry->Register(Type("EDGE_SE2"));
}

}  // namespace

CAIRN_FACTOR_PLUGIN("clashing", RegisterClashing)
