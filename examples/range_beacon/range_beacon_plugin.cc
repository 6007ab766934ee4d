// The range-beacon variable and factor as a plugin: this file plus range_beacon.cc, built as a
// MODULE library linked to cairn::core, make range_beacon_plugin.so. Load it with
//   cairn_optimize --plugins=range_beacon_plugin.so --input=beacon_walk.g2o
// or cairn::LoadFactorPlugin("range_beacon_plugin.so", &registry) in code.
#include "cairn/core/factor_plugin.h"
#include "range_beacon.h"

CAIRN_FACTOR_PLUGIN("range_beacon", cairn_examples::RegisterRangeBeacon)
