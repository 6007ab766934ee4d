#include "cairn/core/manifolds.h"

#include <algorithm>

#include "cairn/core/pose.h"

namespace cairn {
namespace {

void SetIdentity3x3(double* jacobian) {
  std::fill(jacobian, jacobian + 9, 0.0);
  jacobian[0] = jacobian[4] = jacobian[8] = 1.0;
}

}  // namespace

bool SE2Manifold::Plus(const double* x, const double* delta, double* x_plus_delta) const {
  x_plus_delta[0] = x[0] + delta[0];
  x_plus_delta[1] = x[1] + delta[1];
  x_plus_delta[2] = WrapAngle(x[2] + delta[2]);
  return true;
}

bool SE2Manifold::PlusJacobian(const double* /*x*/, double* jacobian) const {
  SetIdentity3x3(jacobian);
  return true;
}

bool SE2Manifold::Minus(const double* y, const double* x, double* y_minus_x) const {
  y_minus_x[0] = y[0] - x[0];
  y_minus_x[1] = y[1] - x[1];
  y_minus_x[2] = WrapAngle(y[2] - x[2]);
  return true;
}

bool SE2Manifold::MinusJacobian(const double* /*x*/, double* jacobian) const {
  SetIdentity3x3(jacobian);
  return true;
}

}  // namespace cairn
