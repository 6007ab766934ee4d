#include "cycle_lagrange.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <unordered_map>
#include <utility>

#include <glog/logging.h>
#include <Eigen/LU>

#include "cycle_line_search.h"

namespace cairn {
namespace internal {
namespace {

// The block pattern of the lower triangle of C H^-1 C^T.
struct ReducedPattern {
  // Incidence: for each edge, the (constraint, step) pairs through it.
  std::vector<std::vector<std::pair<int, int>>> through;
  long long total_steps = 0;  // of all constraints
  size_t most_shared = 0;     // constraints through the most shared edge
  // The stored blocks (l, m), l >= m, and, edge by edge and pair (a, b <= a) by pair, the block
  // each product adds to.
  std::vector<std::pair<int, int>> block_position;
  std::vector<int> pair_block;
};

void BuildIncidence(const CycleProblem& problem, ReducedPattern* pattern) {
  pattern->through.assign(problem.edges(), {});
  pattern->total_steps = 0;
  for (int l = 0; l < problem.constraints(); ++l) {
    const std::vector<CycleStep>& steps = problem.steps(l);
    for (int i = 0; i < static_cast<int>(steps.size()); ++i)
      pattern->through[steps[i].factor].push_back({l, i});
    pattern->total_steps += static_cast<long long>(steps.size());
  }
}

// The work of one C H^-1 C^T: a product per pair of loops through each edge. With the
// fundamental basis the edges near a BFS root lie on most loops: ~L^2 / 2 blocks (dense).
// Refused above options.max_reduced_products.
Status CheckReducedProducts(const CycleSolverOptions& options, int c, ReducedPattern* pattern) {
  double products = 0.0;
  pattern->most_shared = 0;
  for (const std::vector<std::pair<int, int>>& through : pattern->through) {
    const double n = static_cast<double>(through.size());
    products += n * (n + 1) / 2;
    pattern->most_shared = std::max(pattern->most_shared, through.size());
  }
  if (products > static_cast<double>(options.max_reduced_products)) {
    char message[512];
    std::snprintf(
        message, sizeof(message),
        "cycle space (lagrange): C H^-1 C^T of %d constraints (total length %lld, one edge on %zu "
        "of "
        "them) needs %.3g block products per iteration and up to %.3g stored blocks, above "
        "max_reduced_products %.3g: too many overlapping loops for cycle space; use the "
        "vertex-space "
        "solver",
        c, pattern->total_steps, pattern->most_shared, products,
        0.5 * static_cast<double>(c) * (c + 1), static_cast<double>(options.max_reduced_products));
    return Status::FailedPrecondition(message);
  }
  return Status::Ok();
}

// Fills pattern->block_position and pair_block. Counting the stored entries (lower triangle,
// summary->reduced_nonzeros) stops, and the solve is refused, as soon as they pass
// max_reduced_nonzeros, before the whole pattern is built.
Status BuildReducedBlocks(const CycleSolverOptions& options, int d, int c, ReducedPattern* pattern,
                          CycleSolverSummary* summary) {
  const std::vector<std::vector<std::pair<int, int>>>& through = pattern->through;
  const int e = static_cast<int>(through.size());
  std::unordered_map<uint64_t, int> block_of;
  std::vector<std::pair<int, int>>& block_position = pattern->block_position;
  std::vector<int>& pair_block = pattern->pair_block;
  summary->reduced_nonzeros = 0;
  const long long diagonal_entries = d * (d + 1) / 2, block_entries = d * d;
  bool too_dense = false;
  for (int k = 0; k < e && !too_dense; ++k) {
    for (size_t a = 0; a < through[k].size() && !too_dense; ++a) {
      for (size_t b = 0; b <= a; ++b) {
        int l = through[k][a].first, m = through[k][b].first;
        if (l < m) std::swap(l, m);
        const uint64_t key = (static_cast<uint64_t>(l) << 32) | static_cast<uint32_t>(m);
        const auto inserted = block_of.emplace(key, static_cast<int>(block_position.size()));
        if (inserted.second) {
          block_position.push_back({l, m});
          summary->reduced_nonzeros += l == m ? diagonal_entries : block_entries;
          too_dense = static_cast<double>(summary->reduced_nonzeros) > options.max_reduced_nonzeros;
          if (too_dense) break;
        }
        pair_block.push_back(inserted.first->second);
      }
    }
  }
  block_of.clear();
  if (too_dense) {
    char message[512];
    std::snprintf(message, sizeof(message),
                  "cycle space (lagrange): C H^-1 C^T of %d constraints (total length %lld, one "
                  "edge on %zu of "
                  "them) stores more than max_reduced_nonzeros %.3g entries (lower triangle; "
                  "counting stopped "
                  "there: over %.2g%% of dense): too many overlapping loops for cycle space; use "
                  "the vertex-space "
                  "solver",
                  c, pattern->total_steps, pattern->most_shared, options.max_reduced_nonzeros,
                  100.0 * options.max_reduced_nonzeros /
                      (0.5 * static_cast<double>(c) * d * (static_cast<double>(c) * d + 1)));
    return Status::FailedPrecondition(message);
  }
  return Status::Ok();
}

Status BuildReducedPattern(const CycleSolverOptions& options, const CycleProblem& problem,
                           ReducedPattern* pattern, CycleSolverSummary* summary) {
  BuildIncidence(problem, pattern);
  CAIRN_RETURN_IF_ERROR(CheckReducedProducts(options, problem.constraints(), pattern));
  return BuildReducedBlocks(options, problem.d(), problem.constraints(), pattern, summary);
}

// Linearizes the priors and the constraints at the current edge variables.
void Linearize(CycleProblem* problem, LagrangeLinearization* lin) {
  const int d = problem->d();
  const int e = problem->edges();
  const int c = problem->constraints();
  lin->constraint_l1 = 0.0;
  SmallVector r(d);
  Small jk(d, d);
  // Linearize the priors.
  for (int k = 0; k < e; ++k) {
    problem->EvaluatePrior(k, r.data(), jk.data());
    lin->prior_residual.segment(static_cast<Eigen::Index>(k) * d, d) = r;
    lin->j_inverse[k] = Eigen::PartialPivLU<Small>(jk).inverse();
    lin->unconstrained.segment(static_cast<Eigen::Index>(k) * d, d) = lin->j_inverse[k] * r;
  }
  // Linearize the constraints and form B = C J^-1 in place.
  for (int l = 0; l < c; ++l) {
    const std::vector<CycleStep>& steps = problem->steps(l);
    std::vector<double>& jacobians = lin->constraint_jacobians[l];
    jacobians.resize(steps.size() * d * d);
    problem->EvaluateConstraint(l, lin->constraint_error.data() + static_cast<Eigen::Index>(l) * d,
                                jacobians.data());
    lin->constraint_l1 +=
        lin->constraint_error.segment(static_cast<Eigen::Index>(l) * d, d).lpNorm<1>();
    for (size_t i = 0; i < steps.size(); ++i) {
      RowBlock b(jacobians.data() + i * d * d, d, d);
      const Small cl = b;
      // rhs contribution uses C (before scaling): rhs_l = c_l - sum C_li u_k.
      lin->constraint_error.segment(static_cast<Eigen::Index>(l) * d, d) -=
          cl * lin->unconstrained.segment(static_cast<Eigen::Index>(steps[i].factor) * d, d);
      b = cl * lin->j_inverse[steps[i].factor];
    }
  }
}

// C H^-1 C^T = B B^T (lower triangle), its block values summed in `*block_values`.
Eigen::SparseMatrix<double> FormReducedSystem(const ReducedPattern& pattern,
                                              const LagrangeLinearization& lin, int d, int c,
                                              std::vector<double>* block_values) {
  const std::vector<std::vector<std::pair<int, int>>>& through = pattern.through;
  const std::vector<std::vector<double>>& constraint_jacobians = lin.constraint_jacobians;
  // A loop or path repeats no edge, so it meets an edge at most once: each (a, b) pair of an
  // edge is one product, the diagonal (a == b) included once.
  std::fill(block_values->begin(), block_values->end(), 0.0);
  size_t pair = 0;
  for (size_t k = 0; k < through.size(); ++k) {
    for (size_t a = 0; a < through[k].size(); ++a) {
      for (size_t b = 0; b <= a; ++b, ++pair) {
        auto [l, i] = through[k][a];
        auto [m, j] = through[k][b];
        if (l < m) {
          std::swap(l, m);
          std::swap(i, j);
        }
        Eigen::Map<Eigen::MatrixXd> block(
            block_values->data() + static_cast<size_t>(pattern.pair_block[pair]) * d * d, d, d);
        const ConstRowBlock bl(constraint_jacobians[l].data() + static_cast<size_t>(i) * d * d, d,
                               d);
        const ConstRowBlock bm(constraint_jacobians[m].data() + static_cast<size_t>(j) * d * d, d,
                               d);
        block.noalias() += bl * bm.transpose();
      }
    }
  }
  std::vector<Eigen::Triplet<double>> triplets;
  triplets.reserve(block_values->size());
  for (size_t p = 0; p < pattern.block_position.size(); ++p) {
    const auto [l, m] = pattern.block_position[p];
    for (int col = 0; col < d; ++col) {
      for (int row = 0; row < d; ++row) {
        if (l == m && row < col) continue;
        triplets.emplace_back(l * d + row, m * d + col, (*block_values)[p * d * d + col * d + row]);
      }
    }
  }
  Eigen::SparseMatrix<double> reduced(static_cast<Eigen::Index>(c) * d,
                                      static_cast<Eigen::Index>(c) * d);
  reduced.setFromTriplets(triplets.begin(), triplets.end());
  return reduced;
}

// The multipliers: (C H^-1 C^T) lambda = c - C H^-1 g. The pattern is analyzed once
// (`*analyzed`); false if the factorization fails.
bool SolveMultipliers(const Eigen::SparseMatrix<double>& reduced, const Eigen::VectorXd& rhs,
                      ReducedLdlt* ldlt, bool* analyzed, Eigen::VectorXd* lambda) {
  if (!*analyzed) {
    ldlt->analyzePattern(reduced);
    *analyzed = true;
  }
  ldlt->factorize(reduced);
  if (ldlt->info() != Eigen::Success) return false;
  *lambda = ldlt->solve(rhs);
  return true;
}

// The Gauss-Newton step of every edge, its largest entry and f's directional derivative along it.
void ComputeStep(CycleProblem& problem, const LagrangeLinearization& lin,
                 const Eigen::VectorXd& lambda, std::vector<SmallVector>* delta, double* step_norm,
                 double* slope) {
  const int d = problem.d();
  const int e = problem.edges();
  // d_k = -J_k^-1 (r_k + sum_l B_lk^T lambda_l), so J_k d_k = -(r_k + (B^T lambda)_k).
  std::vector<SmallVector> bt_lambda(e, SmallVector::Zero(d));
  AddBTransposeTimes(problem, lin.constraint_jacobians, lambda, &bt_lambda);
  delta->resize(e);
  *step_norm = 0.0;
  *slope = 0.0;  // g^T d of f = chi2 / 2, g_k = J_k^T r_k
  for (int k = 0; k < e; ++k) {
    const auto rk = lin.prior_residual.segment(static_cast<Eigen::Index>(k) * d, d);
    (*delta)[k] = -(lin.unconstrained.segment(static_cast<Eigen::Index>(k) * d, d) +
                    lin.j_inverse[k] * bt_lambda[k]);
    *step_norm = std::max(*step_norm, (*delta)[k].cwiseAbs().maxCoeff());
    *slope -= rk.dot(rk + bt_lambda[k]);
  }
}

// The full step (options.line_search false): chi2 and the worst constraint error after it; the
// edges are put back where they were when either is not finite.
void TakeFullStep(const std::vector<SmallVector>& delta, CycleProblem* problem, double* new_chi2,
                  double* residual) {
  const std::vector<double> start = problem->values();
  for (int k = 0; k < problem->edges(); ++k) problem->Plus(k, delta[k].data());
  *new_chi2 = problem->EdgeChi2();
  *residual = problem->MaxConstraintError();
  if (!std::isfinite(*new_chi2) || !std::isfinite(*residual)) problem->values() = start;
}

}  // namespace

void AddBTransposeTimes(CycleProblem& problem, const std::vector<std::vector<double>>& b_blocks,
                        const Eigen::VectorXd& v, std::vector<SmallVector>* out) {
  const int d = problem.d();
  for (int l = 0; l < problem.constraints(); ++l) {
    const std::vector<CycleStep>& steps = problem.steps(l);
    for (size_t i = 0; i < steps.size(); ++i) {
      const ConstRowBlock b(b_blocks[l].data() + i * d * d, d, d);
      (*out)[steps[i].factor] += b.transpose() * v.segment(static_cast<Eigen::Index>(l) * d, d);
    }
  }
}

// (a) Constrained Gauss-Newton with Lagrange multipliers (the paper's equations 7-8):
//   min 1/2 sum |r_k + J_k dk|^2  s.t.  c + C d = 0
//   (C H^-1 C^T) lambda = c - C H^-1 g,   d_k = -H_k^-1 (g_k + C_k^T lambda),
// H_k = J_k^T J_k, g_k = J_k^T r_k, so H_k^-1 g_k = J_k^-1 r_k and with B_lk = C_lk J_k^-1,
// C H^-1 C^T = B B^T: block (l, m) sums B_lk B_mk^T over the edges the two loops share.
Status SolveLagrange(const CycleSolverOptions& options, CycleProblem* problem,
                     CycleSolverSummary* summary) {
  const int d = problem->d();
  const int e = problem->edges();
  const int c = problem->constraints();
  ReducedPattern pattern;
  CAIRN_RETURN_IF_ERROR(BuildReducedPattern(options, *problem, &pattern, summary));
  LagrangeLinearization lin;
  lin.constraint_jacobians.resize(c);
  lin.constraint_error.resize(static_cast<Eigen::Index>(c) * d);
  lin.j_inverse.assign(e, Small(d, d));
  lin.unconstrained.resize(static_cast<Eigen::Index>(e) * d);
  lin.prior_residual.resize(static_cast<Eigen::Index>(e) * d);
  std::vector<double> block_values(pattern.block_position.size() * d * d);
  ReducedLdlt ldlt;
  bool analyzed = false;
  double chi2 = problem->EdgeChi2();
  summary->termination = "NO_CONVERGENCE";
  double nu = 0.0;  // the merit function's penalty weight
  double best_residual = INFINITY;
  int stalled_iterations = 0;
  for (int iteration = 1; iteration <= options.max_iterations; ++iteration) {
    Linearize(problem, &lin);
    const Eigen::SparseMatrix<double> reduced =
        FormReducedSystem(pattern, lin, d, c, &block_values);
    Eigen::VectorXd lambda;
    if (c > 0 && !SolveMultipliers(reduced, lin.constraint_error, &ldlt, &analyzed, &lambda)) {
      summary->termination = "FAILURE";
      break;
    }
    std::vector<SmallVector> delta;
    double step_norm = 0.0, slope = 0.0;
    ComputeStep(*problem, lin, lambda, &delta, &step_norm, &slope);
    summary->iterations = iteration;
    if (!std::isfinite(step_norm) || !std::isfinite(slope) ||
        (c > 0 && !std::isfinite(lambda.sum()))) {
      summary->termination = "FAILURE";
      break;
    }
    double new_chi2 = 0.0, residual = 0.0;
    if (!options.line_search) {
      TakeFullStep(delta, problem, &new_chi2, &residual);  // not finite: FAILURE below
    } else {
      double alpha = 1.0;
      if (!MeritLineSearch(lin, ldlt, lambda, delta, slope, chi2, problem, &nu, &new_chi2, &alpha,
                           summary)) {
        summary->termination = "FAILURE";
        break;
      }
      residual = problem->MaxConstraintError();
      step_norm *= alpha;
    }
    if (!std::isfinite(new_chi2) || !std::isfinite(residual)) {
      summary->termination = "FAILURE";
      break;
    }
    const double change = std::abs(new_chi2 - chi2);
    chi2 = new_chi2;
    VLOG(1) << "cycle lagrange " << iteration << ": chi2 " << chi2 << " max loop error "
            << residual;
    const bool flat =
        change <= options.function_tolerance * std::max(chi2, 1e-300) || step_norm < 1e-15;
    if (residual <= options.constraint_tolerance && flat) {
      summary->termination = "CONVERGENCE";
      break;
    }
    // Round-off floor: a loop of tens of thousands of steps spanning kilometres composes to an
    // error of ~1e-8 m in double precision, above constraint_tolerance. Stop when chi2 stays
    // flat and the worst loop error, already below stall_tolerance, has not fallen by 10% for
    // three iterations.
    if (residual < 0.9 * best_residual || !flat || residual > options.stall_tolerance) {
      best_residual = std::min(best_residual, residual);
      stalled_iterations = 0;
    } else if (++stalled_iterations >= 3) {
      summary->termination = "STALLED";
      break;
    }
  }
  return Status::Ok();
}

}  // namespace internal
}  // namespace cairn
