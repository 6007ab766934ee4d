// A plugin registering a new tag and one that a registry with the built-ins already has
// (EDGE_SE2): loading it there must register neither.
#include <memory>

#include "cairn/core/factor_plugin.h"

namespace {

cairn::FactorType Type(const char* tag) {
  cairn::FactorType type;
  type.name = "clashing";
  type.tag = tag;
  type.vertex_types = {cairn::kVertexSE2Tag, cairn::kVertexSE2Tag};
  type.measurement_size = 3;
  type.error_size = 3;
  type.make_cost = [](const cairn::Factor&) { return std::unique_ptr<ceres::CostFunction>(); };
  return type;
}

cairn::Status RegisterClashing(cairn::FactorRegistry* registry) {
  CAIRN_RETURN_IF_ERROR(registry->Register(Type("TEST_PLUGIN_NEW")));
  return registry->Register(Type("EDGE_SE2"));
}

}  // namespace

CAIRN_FACTOR_PLUGIN("clashing", RegisterClashing)
