#include "planar_motion.h"

#include "cairn/core/autodiff_factor.h"
#include "planar_motion_error.h"

namespace cairn_examples {

std::unique_ptr<ceres::CostFunction> MakePlanarMotionCost(const Eigen::Matrix3d& information) {
  return cairn::MakeAutoDiffCost<PlanarMotionError, 3, 7, 7>(PlanarMotionError(), information);
}

cairn::FactorType PlanarMotionFactorType() {
  // Relative, so not is_absolute: a component keeps its gauge vertex. No predict_forward: it
  // says nothing about where b is in the plane, so initial guesses come from other factors.
  return cairn::AutoDiffFactorType<PlanarMotionError, 3, 7, 7>(
      "planar_motion_se3", kPlanarMotionTag, {cairn::kVertexSE3Tag, cairn::kVertexSE3Tag},
      /*measurement_size=*/0, [](const cairn::Factor&) { return PlanarMotionError(); });
}

cairn::Status RegisterPlanarMotionFactor(cairn::FactorRegistry* registry) {
  return registry->Register(PlanarMotionFactorType());
}

}  // namespace cairn_examples
