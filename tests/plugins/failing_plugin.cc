// A plugin whose registration registers one type, then fails: nothing may arrive.
#include <memory>

#include "cairn/core/factor_plugin.h"

namespace {

cairn::Status RegisterFailing(cairn::FactorRegistry* registry) {
  cairn::FactorType type;
  type.name = "failing";
  type.tag = "TEST_PLUGIN_FIRST";
  type.vertex_types = {cairn::kVertexSE2Tag};
  type.measurement_size = 1;
  type.error_size = 1;
  type.make_cost = [](const cairn::Factor&) { return std::unique_ptr<ceres::CostFunction>(); };
  CAIRN_RETURN_IF_ERROR(registry->Register(type));
  return cairn::Status::FailedPrecondition("no calibration file");
}

}  // namespace

CAIRN_FACTOR_PLUGIN("failing", RegisterFailing)
