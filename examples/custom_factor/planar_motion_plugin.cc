// The planar-motion factor as a plugin: this file plus planar_motion.cc, built as a MODULE
// library linked to cairn::core, make planar_motion_plugin.so, which exports only the entry
// point. Load it with
//   cairn_optimize --plugins=planar_motion_plugin.so --input=planar_loop.g2o
// or cairn::LoadFactorPlugin("planar_motion_plugin.so", &registry) in code.
#include "cairn/core/factor_plugin.h"
#include "planar_motion.h"

CAIRN_FACTOR_PLUGIN("planar_motion", cairn_examples::RegisterPlanarMotionFactor)
