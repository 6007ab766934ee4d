// A plugin that registers nothing: almost certainly a mistake, so an error.
#include "cairn/core/factor_plugin.h"

namespace {

cairn::Status RegisterNothing(cairn::FactorRegistry*) { return cairn::Status::Ok(); }

}  // namespace

CAIRN_FACTOR_PLUGIN("empty", RegisterNothing)
