#include "planar_motion.h"

#include <Eigen/Cholesky>
#include <ceres/autodiff_cost_function.h>

#include "planar_motion_error.h"

namespace cairn_examples {

std::unique_ptr<ceres::CostFunction> MakePlanarMotionCost(const Eigen::Matrix3d& information) {
  const Eigen::Matrix3d sqrt_information = information.llt().matrixU();
  return std::make_unique<ceres::AutoDiffCostFunction<PlanarMotionError, 3, 7, 7>>(
      new PlanarMotionError(sqrt_information));
}

cairn::FactorType PlanarMotionFactorType() {
  cairn::FactorType type;
  type.name = "planar_motion_se3";
  type.tag = kPlanarMotionTag;
  type.vertex_types = {cairn::kVertexSE3Tag, cairn::kVertexSE3Tag};
  type.measurement_size = 0;
  type.error_size = 3;
  type.make_cost = [](const cairn::Factor& factor) {
    return MakePlanarMotionCost(factor.information);
  };
  // Relative, so not is_absolute: a component keeps its gauge vertex. No predict_forward: it
  // says nothing about where b is in the plane, so initial guesses come from other factors.
  return type;
}

cairn::Status RegisterPlanarMotionFactor(cairn::FactorRegistry* registry) {
  return registry->Register(PlanarMotionFactorType());
}

}  // namespace cairn_examples
