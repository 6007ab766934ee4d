#ifndef CAIRN_CORE_ROBUST_KERNEL_H_
#define CAIRN_CORE_ROBUST_KERNEL_H_

#include <memory>
#include <string>

#include <ceres/loss_function.h>

#include "cairn/core/status.h"

namespace cairn {

// A robust kernel rho(s) applied to one factor's chi2 s = e^T Omega e (Ceres' LossFunction
// convention: the factor contributes rho(s) instead of s to the objective). `width` is in
// whitened-error units, i.e. the square root of the chi2 where the kernel starts to bend:
//   huber   rho(s) = s for s <= w^2, else 2 w sqrt(s) - w^2        (ceres::HuberLoss(w))
//   cauchy  rho(s) = w^2 log(1 + s / w^2)                          (ceres::CauchyLoss(w))
//   tukey   rho(s) = w^2 / 3 (1 - (1 - s / w^2)^3) for s <= w^2, else w^2 / 3
//   (ceres::TukeyLoss(w))
//   dcs     Dynamic Covariance Scaling (Agarwal et al., ICRA 2013) with Phi = w^2: the error is
//           scaled by min(1, 2 Phi / (Phi + s)), i.e. rho'(s) = min(1, 2 Phi / (Phi + s))^2,
//           rho(s) = s for s <= Phi, else Phi (3 s - Phi) / (Phi + s) (bounded by 3 Phi). It is
//           the closed form of switchable constraints with switch prior variance 1 / Phi.
struct RobustKernel {
  enum class Type { kNone, kHuber, kCauchy, kTukey, kDcs };
  Type type = Type::kNone;
  double width = 1.0;

  Status Validate() const;  // width positive and finite
};

Status ParseRobustKernelType(const std::string& name,
                             RobustKernel::Type* type);  // none|huber|cauchy|tukey|dcs
const char* RobustKernelTypeName(RobustKernel::Type type);

// The Ceres loss for `kernel`; nullptr for kNone (a plain squared loss). Ceres takes ownership
// when it is added to a problem with the default ownership.
std::unique_ptr<ceres::LossFunction> MakeLossFunction(const RobustKernel& kernel);

// Ceres' loss for DCS (see RobustKernel).
class DcsLoss final : public ceres::LossFunction {
 public:
  explicit DcsLoss(double phi) : phi_(phi) {}
  void Evaluate(double s, double rho[3]) const override;

 private:
  const double phi_;
};

}  // namespace cairn

#endif  // CAIRN_CORE_ROBUST_KERNEL_H_
