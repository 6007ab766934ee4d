#include "cairn/solvers/chi_square.h"

#include <cmath>
#include <limits>

namespace cairn {
namespace {

constexpr double kEpsilon = 1e-15;
constexpr int kMaxTerms = 1000;

// P(a, x) by its power series (x < a + 1).
double LowerGammaSeries(double a, double x) {
  double term = 1.0 / a, sum = term;
  for (int n = 1; n < kMaxTerms; ++n) {
    term *= x / (a + n);
    sum += term;
    if (std::abs(term) < std::abs(sum) * kEpsilon) break;
  }
  return sum * std::exp(-x + a * std::log(x) - std::lgamma(a));
}

// 1 - P(a, x) by its continued fraction (x >= a + 1), modified Lentz.
double UpperGammaFraction(double a, double x) {
  constexpr double kTiny = 1e-300;
  double b = x + 1.0 - a, c = 1.0 / kTiny, d = 1.0 / b, h = d;
  for (int n = 1; n < kMaxTerms; ++n) {
    const double an = -n * (n - a);
    b += 2.0;
    d = an * d + b;
    if (std::abs(d) < kTiny) d = kTiny;
    c = b + an / c;
    if (std::abs(c) < kTiny) c = kTiny;
    d = 1.0 / d;
    const double delta = d * c;
    h *= delta;
    if (std::abs(delta - 1.0) < kEpsilon) break;
  }
  return std::exp(-x + a * std::log(x) - std::lgamma(a)) * h;
}

// The x >= 0 where `below` (true below the quantile, false above it) turns false, by doubling
// then bisection to 1e-12 relative.
template <typename Below>
double QuantileWhere(int dof, const Below& below) {
  double low = 0.0, high = dof + 10.0 * std::sqrt(2.0 * dof) + 10.0;
  while (below(high)) high *= 2.0;
  for (int i = 0; i < 200 && high - low > 1e-12 * high; ++i) {
    const double middle = 0.5 * (low + high);
    (below(middle) ? low : high) = middle;
  }
  return 0.5 * (low + high);
}

}  // namespace

double ChiSquareCdf(int dof, double x) {
  if (dof < 1 || std::isnan(x)) return std::numeric_limits<double>::quiet_NaN();
  if (!(x > 0.0)) return 0.0;
  if (std::isinf(x)) return 1.0;
  const double a = 0.5 * dof, half = 0.5 * x;
  return half < a + 1.0 ? LowerGammaSeries(a, half) : 1.0 - UpperGammaFraction(a, half);
}

double ChiSquareTail(int dof, double x) {
  if (dof < 1 || std::isnan(x)) return std::numeric_limits<double>::quiet_NaN();
  if (!(x > 0.0)) return 1.0;
  if (std::isinf(x)) return 0.0;
  const double a = 0.5 * dof, half = 0.5 * x;
  return half < a + 1.0 ? 1.0 - LowerGammaSeries(a, half) : UpperGammaFraction(a, half);
}

double ChiSquareTailQuantile(int dof, double tail) {
  if (dof < 1 || !(tail > 0.0 && tail < 1.0)) return std::numeric_limits<double>::quiet_NaN();
  return QuantileWhere(dof, [&](double x) { return ChiSquareTail(dof, x) > tail; });
}

double ChiSquareQuantile(int dof, double probability) {
  if (dof < 1 || !(probability > 0.0 && probability < 1.0))
    return std::numeric_limits<double>::quiet_NaN();
  // Each side of the median from its own side's probability: 1 - p is exact for p >= 0.5, p
  // itself below it (1 - p would round away a small p).
  if (probability >= 0.5) return ChiSquareTailQuantile(dof, 1.0 - probability);
  return QuantileWhere(dof, [&](double x) { return ChiSquareCdf(dof, x) < probability; });
}

}  // namespace cairn
