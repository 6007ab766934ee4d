#ifndef CAIRN_SOLVERS_CHI_SQUARE_H_
#define CAIRN_SOLVERS_CHI_SQUARE_H_

namespace cairn {

// The chi-square distribution with `dof` degrees of freedom: P(X <= x) (the regularized lower
// incomplete gamma function P(dof / 2, x / 2), by its series below dof / 2 + 1 and its continued
// fraction above, to ~1e-14), and its quantile: the x with P(X <= x) = probability (probability
// in (0, 1), dof >= 1; NaN otherwise; above the median, ChiSquareTailQuantile of 1 - probability).
// A factor's chi2 at its true value is chi-square distributed with its error size as degrees of
// freedom, so the quantile is an inlier threshold.
double ChiSquareCdf(int dof, double x);
double ChiSquareQuantile(int dof, double probability);

// The upper tail P(X > x), computed as such (no 1 - P cancellation), and its quantile: the x with
// P(X > x) = tail, by bisection, for tails down to ~1e-300 (tail in (0, 1), dof >= 1; NaN
// otherwise): thresholds of tiny tail probability, e.g. one test's share of a family's.
double ChiSquareTail(int dof, double x);
double ChiSquareTailQuantile(int dof, double tail);

}  // namespace cairn

#endif  // CAIRN_SOLVERS_CHI_SQUARE_H_
