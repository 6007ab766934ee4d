#include "cairn/core/robust_kernel.h"

#include <cmath>

#include "cairn/core/enum_names.h"

namespace cairn {

Status RobustKernel::Validate() const {
  if (!(width > 0.0) || !std::isfinite(width)) {
    return Status::InvalidArgument("robust kernel width must be positive and finite, got " +
                                   std::to_string(width));
  }
  return Status::Ok();
}

constexpr internal::EnumName<RobustKernel::Type> kRobustKernelTypeNames[] = {
    {RobustKernel::Type::kNone, "none"},
    {RobustKernel::Type::kHuber, "huber"},
    {RobustKernel::Type::kCauchy, "cauchy"},
    {RobustKernel::Type::kTukey, "tukey"},
    {RobustKernel::Type::kDcs, "dcs"}};

CAIRN_ENUM_NAME_FUNCTIONS(RobustKernel::Type, kRobustKernelTypeNames, "robust kernel",
                          ParseRobustKernelType, RobustKernelTypeName)

std::unique_ptr<ceres::LossFunction> MakeLossFunction(const RobustKernel& kernel) {
  switch (kernel.type) {
    case RobustKernel::Type::kNone:
      return nullptr;
    case RobustKernel::Type::kHuber:
      return std::make_unique<ceres::HuberLoss>(kernel.width);
    case RobustKernel::Type::kCauchy:
      return std::make_unique<ceres::CauchyLoss>(kernel.width);
    case RobustKernel::Type::kTukey:
      return std::make_unique<ceres::TukeyLoss>(kernel.width);
    case RobustKernel::Type::kDcs:
      return std::make_unique<DcsLoss>(kernel.width * kernel.width);
  }
  return nullptr;
}

void DcsLoss::Evaluate(double s, double rho[3]) const {
  if (s <= phi_) {
    rho[0] = s;
    rho[1] = 1.0;
    rho[2] = 0.0;
    return;
  }
  const double sum = phi_ + s;
  rho[0] = phi_ * (3.0 * s - phi_) / sum;
  rho[1] = 4.0 * phi_ * phi_ / (sum * sum);
  rho[2] = -8.0 * phi_ * phi_ / (sum * sum * sum);
}

}  // namespace cairn
