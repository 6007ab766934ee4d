#include "consistency.h"

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include <Eigen/Cholesky>

#include "cairn/solvers/chi_square.h"
#include "cairn/solvers/covariance.h"
#include "cairn/solvers/gauge.h"

namespace cairn {
namespace internal {

double ThreeSigmaProbability() { return std::erf(3.0 / std::sqrt(2.0)); }

Status CompareEllipsoids(const Eigen::MatrixXd& full, const Eigen::MatrixXd& coarse, int samples,
                         std::mt19937_64* rng, double* full_mass_outside_coarse,
                         double* coarse_volume_outside_full) {
  const int d = static_cast<int>(full.rows());
  Eigen::LLT<Eigen::MatrixXd> full_llt(full), coarse_llt(coarse);
  if (full_llt.info() != Eigen::Success || coarse_llt.info() != Eigen::Success) {
    return Status::FailedPrecondition("a covariance is not positive definite");
  }
  const double q = ChiSquareQuantile(d, ThreeSigmaProbability());
  const Eigen::MatrixXd full_l = full_llt.matrixL();
  const Eigen::MatrixXd coarse_l = coarse_llt.matrixL();
  std::normal_distribution<double> normal;
  std::uniform_real_distribution<double> uniform;
  int outside_coarse = 0, outside_full = 0;
  Eigen::VectorXd z(d);
  for (int s = 0; s < samples; ++s) {
    for (int i = 0; i < d; ++i) z[i] = normal(*rng);
    // x ~ N(0, full); outside the coarse ellipsoid when x^T coarse^-1 x > q.
    const Eigen::VectorXd x = full_l * z;
    if (coarse_llt.matrixL().solve(x).squaredNorm() > q) ++outside_coarse;
    // y uniform in the coarse ellipsoid {y^T coarse^-1 y <= q}: a uniform point of the unit ball
    // (direction z / |z|, radius u^(1/d)) mapped by sqrt(q) L_coarse.
    for (int i = 0; i < d; ++i) z[i] = normal(*rng);
    const double radius = std::pow(uniform(*rng), 1.0 / d);
    const Eigen::VectorXd y = std::sqrt(q) * radius * (coarse_l * z.normalized());
    if (full_llt.matrixL().solve(y).squaredNorm() > q) ++outside_full;
  }
  *full_mass_outside_coarse = static_cast<double>(outside_coarse) / samples;
  *coarse_volume_outside_full = static_cast<double>(outside_full) / samples;
  return Status::Ok();
}

Status CompareWithFullProblem(const PoseGraph& full_in, const PoseGraph& coarse_in, int level,
                              const HierarchyOptions& options, const OptimizerOptions& full_options,
                              ConsistencyReport* report) {
  PoseGraph full = full_in;
  PoseGraph coarse = coarse_in;
  // Same gauge in both: where cairn's gauge rule (gauge.h) holds a coarse component's gauge node
  // whole, that node is FIX'd in the coarse graph and (the same vertex) in the full one, whose
  // own rule would pick its lowest id instead. (Coarse levels carry no FIX'd nodes; a component
  // with one would keep just those.)
  std::vector<VertexId> gauge;
  std::vector<char> used(coarse.vertices().size(), 0);
  const GaugeChoice choice = ChooseGauge(GaugeInputOf(coarse));
  for (const GaugeChoice::Component& component : choice.components) {
    if (component.has_fixed || choice.hold[component.root] != GaugeHold::kWhole) continue;
    const VertexId id = coarse.vertices()[component.root].id;
    gauge.push_back(id);
    CAIRN_RETURN_IF_ERROR(coarse.SetFixed(id, true));
    CAIRN_RETURN_IF_ERROR(full.SetFixed(id, true));
  }
  for (const Factor& factor : coarse.factors()) {
    for (VertexId id : factor.vertices) used[coarse.VertexIndex(id)] = 1;
  }
  OptimizerSummary summary;
  if (full.factors().empty()) {  // nothing to compare (a single vertex)
    *report = ConsistencyReport();
    report->level = level;
    return full_options.Validate();
  }
  CAIRN_RETURN_IF_ERROR(Optimize(&full, full_options, &summary).WithPrefix("full problem"));
  // Marginals are blocks of the inverse Hessian at an optimum: the coarse graph is optimized too
  // (from the hierarchy's estimate), so both sides are linearized at their own optimum.
  double coarse_chi2_at_estimate = 0.0, coarse_chi2 = 0.0;
  bool converged = summary.converged;
  if (!coarse.factors().empty()) {
    OptimizerSummary coarse_summary;
    OptimizerOptions coarse_options = full_options;
    coarse_options.initial_guess =
        InitialGuess::kEstimates;  // chi2 at the hierarchy's estimate first
    CAIRN_RETURN_IF_ERROR(
        Optimize(&coarse, coarse_options, &coarse_summary).WithPrefix("coarse problem"));
    coarse_chi2_at_estimate = coarse_summary.initial_chi2;
    coarse_chi2 = coarse_summary.final_chi2;
    converged = converged && coarse_summary.converged;
  }
  std::vector<VertexId> ids;
  for (size_t i = 0; i < coarse.vertices().size(); ++i) {
    const VertexId id = coarse.vertices()[i].id;
    if (used[i] && std::find(gauge.begin(), gauge.end(), id) == gauge.end()) ids.push_back(id);
  }
  ConsistencyReport out;
  out.level = level;
  out.full_chi2 = summary.final_chi2;
  out.converged = converged;
  out.coarse_chi2_at_estimate = coarse_chi2_at_estimate;
  out.coarse_chi2 = coarse_chi2;
  if (!ids.empty()) {
    std::vector<VertexCovariance> full_cov, coarse_cov;
    CAIRN_RETURN_IF_ERROR(
        ComputeMarginalCovariances(full, ids, &full_cov).WithPrefix("full marginals"));
    CAIRN_RETURN_IF_ERROR(
        ComputeMarginalCovariances(coarse, ids, &coarse_cov).WithPrefix("coarse marginals"));
    std::mt19937_64 rng(options.consistency_seed);
    for (size_t i = 0; i < ids.size(); ++i) {
      if (full_cov[i].gauge || coarse_cov[i].gauge) continue;
      ConsistencyEntry entry;
      entry.id = ids[i];
      if (!CompareEllipsoids(full_cov[i].covariance, coarse_cov[i].covariance,
                             options.consistency_samples, &rng, &entry.full_mass_outside_coarse,
                             &entry.coarse_volume_outside_full)
               .ok()) {
        continue;  // a rotation held by a position-prior gauge: not comparable
      }
      out.mean_full_mass_outside_coarse += entry.full_mass_outside_coarse;
      out.mean_coarse_volume_outside_full += entry.coarse_volume_outside_full;
      out.entries.push_back(entry);
    }
    if (!out.entries.empty()) {
      out.mean_full_mass_outside_coarse /= out.entries.size();
      out.mean_coarse_volume_outside_full /= out.entries.size();
    }
  }
  *report = std::move(out);
  return Status::Ok();
}

}  // namespace internal
}  // namespace cairn
