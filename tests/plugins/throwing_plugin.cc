// A plugin whose registration throws: the loader turns it into a Status.
#include <stdexcept>

#include "cairn/core/factor_plugin.h"

namespace {

cairn::Status RegisterThrowing(cairn::FactorRegistry*) {
  throw std::runtime_error("out of coffee");
}

}  // namespace

CAIRN_FACTOR_PLUGIN("throwing", RegisterThrowing)
