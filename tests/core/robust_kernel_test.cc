// Robust kernels: the documented rho(s) of each, derivatives against finite differences, DCS'
// scale factor, names and validation.
#include "cairn/core/robust_kernel.h"

#include <cmath>

#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "test_util.h"

namespace cairn {
namespace {

using Type = RobustKernel::Type;

constexpr Type kRobustTypes[] = {Type::kHuber, Type::kCauchy, Type::kTukey, Type::kDcs};

double Rho(const ceres::LossFunction& loss, double s, int derivative) {
  double rho[3];
  loss.Evaluate(s, rho);
  return rho[derivative];
}

// rho(s) as documented in robust_kernel.h, written out independently of Ceres.
double DocumentedRho(Type type, double w, double s) {
  const double b = w * w;
  switch (type) {
    case Type::kHuber:
      return s <= b ? s : 2.0 * w * std::sqrt(s) - b;
    case Type::kCauchy:
      return b * std::log1p(s / b);
    case Type::kTukey:
      return s <= b ? b / 3.0 * (1.0 - std::pow(1.0 - s / b, 3)) : b / 3.0;
    case Type::kDcs:
      return s <= b ? s : b * (3.0 * s - b) / (b + s);
    case Type::kNone:
      return s;
  }
  return 0.0;
}

TEST(RobustKernelTest, EachKernelIsTheDocumentedFunctionWithConsistentDerivatives) {
  for (Type type : kRobustTypes) {
    for (double width : {0.5, 1.0, 3.0}) {
      SCOPED_TRACE(std::string(RobustKernelTypeName(type)) + " width " + std::to_string(width));
      const std::unique_ptr<ceres::LossFunction> loss = MakeLossFunction({type, width});
      ASSERT_NE(loss, nullptr);
      for (double s : {0.0, 0.01, 0.2, 0.9 * width * width, 1.1 * width * width, 4.0, 30.0, 1e4}) {
        EXPECT_NEAR(Rho(*loss, s, 0), DocumentedRho(type, width, s), 1e-9 * (1.0 + s)) << "s " << s;
        if (s == 0.0) {
          EXPECT_DOUBLE_EQ(Rho(*loss, s, 1), 1.0);  // quadratic near zero: small errors unchanged
          continue;
        }
        const double h = 1e-6 * s;
        const double slope = (Rho(*loss, s + h, 0) - Rho(*loss, s - h, 0)) / (2 * h);
        const double curvature = (Rho(*loss, s + h, 1) - Rho(*loss, s - h, 1)) / (2 * h);
        EXPECT_NEAR(Rho(*loss, s, 1), slope, 1e-5 * (1.0 + std::abs(slope))) << "s " << s;
        EXPECT_NEAR(Rho(*loss, s, 2), curvature, 1e-4 * (1.0 + std::abs(curvature))) << "s " << s;
      }
      // Robust: a large error costs far less than its square.
      EXPECT_LT(Rho(*loss, 1e6, 0), 1e-2 * 1e6);
    }
  }
}

TEST(RobustKernelTest, DcsScalesTheErrorAsThePaper) {
  const double phi = 2.0;
  const DcsLoss loss(phi);
  for (double s : {0.5, 2.0, 3.0, 10.0, 1000.0}) {
    // The error e becomes scale * e with scale = min(1, 2 phi / (phi + s)); the weight on the
    // squared error is rho'(s) = scale^2.
    const double scale = std::min(1.0, 2.0 * phi / (phi + s));
    EXPECT_NEAR(Rho(loss, s, 1), scale * scale, 1e-14) << s;
  }
  EXPECT_NEAR(Rho(loss, phi * (1 + 1e-12), 0), phi, 1e-9);  // continuous at Phi
  EXPECT_LT(Rho(loss, 1e12, 0), 3.0 * phi);                 // bounded by 3 Phi
}

TEST(RobustKernelTest, NoneIsNoLossFunction) {
  EXPECT_EQ(MakeLossFunction(RobustKernel()), nullptr);
}

TEST(RobustKernelTest, NamesRoundTripAndBadInputIsRejected) {
  testing::ExpectNamesRoundTrip<Type>(
      ParseRobustKernelType, RobustKernelTypeName,
      {Type::kNone, Type::kHuber, Type::kCauchy, Type::kDcs, Type::kTukey}, "welsch");

  EXPECT_TRUE((RobustKernel{Type::kHuber, 1.0}).Validate().ok());
  EXPECT_FALSE((RobustKernel{Type::kHuber, 0.0}).Validate().ok());
  EXPECT_FALSE((RobustKernel{Type::kCauchy, -1.0}).Validate().ok());
  EXPECT_FALSE((RobustKernel{Type::kDcs, std::nan("")}).Validate().ok());
  EXPECT_FALSE((RobustKernel{Type::kTukey, INFINITY}).Validate().ok());
}

}  // namespace
}  // namespace cairn
