#include "cycle_line_search.h"

#include <algorithm>
#include <chrono>
#include <cmath>

namespace cairn {
namespace internal {
namespace {

using Clock = std::chrono::steady_clock;
double Since(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

}  // namespace

bool MeritLineSearch(const LagrangeLinearization& lin, const ReducedLdlt& ldlt,
                     const Eigen::VectorXd& lambda, const std::vector<SmallVector>& delta,
                     double slope, double chi2, CycleProblem* problem, double* nu, double* new_chi2,
                     double* alpha, CycleSolverSummary* summary) {
  const int d = problem->d();
  const int e = problem->edges();
  const int c = problem->constraints();
  const double constraint_l1 = lin.constraint_l1;
  // l1 exact-penalty merit phi = chi2 / 2 + nu ||c||_1 with nu >= 1.1 ||lambda||_inf (never
  // decreased), so the step is a descent direction: D = g^T d - nu ||c||_1 <= -|J d|^2 - (nu -
  // ||lambda||_inf) ||c||_1. Armijo backtracking on D; a rejected full step first tries the
  // second-order correction d + d2, d2 = -H^-1 C^T (C H^-1 C^T)^-1 c(x + d) (same factorization),
  // which avoids the Maratos effect (full steps rejected near the optimum because of the loops'
  // curvature). A 1e-13 relative slack on phi so round-off at the optimum does not fail the search.
  const double lambda_max = c > 0 ? lambda.cwiseAbs().maxCoeff() : 0.0;
  *nu = std::max(*nu, 1.1 * lambda_max);
  const double phi0 = 0.5 * chi2 + *nu * constraint_l1;
  const double derivative = std::min(slope - *nu * constraint_l1, 0.0);
  const double slack = 1e-13 * std::abs(phi0);
  const std::vector<double> start = problem->values();
  Eigen::VectorXd errors;
  // Sets Y = start (+) length d (+) correction and returns phi there (infinity if not finite).
  auto merit_at = [&](double length, const std::vector<SmallVector>* correction,
                      double* trial_chi2) {
    ++summary->merit_evaluations;
    const Clock::time_point trial_start = Clock::now();
    problem->values() = start;
    for (int k = 0; k < e; ++k) {
      const SmallVector step = length * delta[k];
      problem->Plus(k, step.data());
      if (correction != nullptr) problem->Plus(k, (*correction)[k].data());
    }
    *trial_chi2 = problem->EdgeChi2();
    const bool finite = std::isfinite(*trial_chi2) && problem->ConstraintErrors(&errors);
    summary->line_search_seconds += Since(trial_start);
    return finite ? 0.5 * *trial_chi2 + *nu * errors.lpNorm<1>() : double{INFINITY};
  };
  *alpha = 1.0;
  bool accepted = false;
  const double phi_full = merit_at(1.0, nullptr, new_chi2);
  if (phi_full <= phi0 + 1e-4 * derivative + slack) {
    accepted = true;
  } else if (c > 0 && std::isfinite(phi_full)) {
    // errors holds c(x + d).
    const Eigen::VectorXd mu = ldlt.solve(errors);
    std::vector<SmallVector> correction(e, SmallVector::Zero(d));
    AddBTransposeTimes(*problem, lin.constraint_jacobians, mu, &correction);
    for (int k = 0; k < e; ++k) correction[k] = -(lin.j_inverse[k] * correction[k]);
    if (merit_at(1.0, &correction, new_chi2) <= phi0 + 1e-4 * derivative + slack) {
      accepted = true;
      ++summary->second_order_corrections;
    }
  }
  while (!accepted && *alpha > 1e-10) {
    *alpha *= 0.5;
    ++summary->line_search_steps;
    accepted = merit_at(*alpha, nullptr, new_chi2) <= phi0 + 1e-4 * *alpha * derivative + slack;
  }
  if (!accepted) problem->values() = start;
  return accepted;
}

}  // namespace internal
}  // namespace cairn
