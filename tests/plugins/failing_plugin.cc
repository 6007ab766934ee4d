// A plugin whose registration registers one type, then fails: nothing may arrive.
#include "test_plugin.h"

namespace {

cairn::Status RegisterFailing(cairn::FactorRegistry* registry) {
  CAIRN_RETURN_IF_ERROR(registry->Register(
      cairn_test_plugins::ShapeOnly("failing", "TEST_PLUGIN_FIRST", {cairn::kVertexSE2Tag}, 1, 1)));
  return cairn::Status::FailedPrecondition("no calibration file");
}

}  // namespace

CAIRN_FACTOR_PLUGIN("failing", RegisterFailing)
