#include "cairn/solvers/cycle_space_solver.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <memory>
#include <unordered_map>
#include <utility>

#include <Eigen/Core>
#include <Eigen/LU>
#include <Eigen/OrderingMethods>
#include <Eigen/SparseCholesky>
#include <Eigen/SparseCore>
#include <ceres/problem.h>
#include <ceres/solver.h>

#include "cairn/solvers/cycle_basis.h"
#include "cairn/core/manifolds.h"
#include "cairn/solvers/optimizer.h"
#include "cairn/core/pose.h"
#include "cairn/factors/loop_cycle.h"
#include "cairn/factors/relative_pose_se2.h"
#include "cairn/factors/relative_pose_se3.h"

namespace cairn {
namespace {

using Clock = std::chrono::steady_clock;
double Since(Clock::time_point start) { return std::chrono::duration<double>(Clock::now() - start).count(); }

using Ambient = std::array<double, kMaxVertexAmbientSize>;
// d x d blocks and d-vectors (d = 3 or 6) without heap allocation.
using Small = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::ColMajor, 6, 6>;
using SmallVector = Eigen::Matrix<double, Eigen::Dynamic, 1, Eigen::ColMajor, 6, 1>;
using RowBlock = Eigen::Map<Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>>;
using ConstRowBlock = Eigen::Map<const Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>>;

// X^-1 * Y and X * Y in the ambient layout of `kind`.
Ambient Between(VertexKind kind, const double* x, const double* y) {
  Ambient out{};
  if (kind == VertexKind::kSE2) {
    SE2::FromArray(x).Between(SE2::FromArray(y)).ToArray(out.data());
  } else {
    SE3::FromArray(x).Between(SE3::FromArray(y)).ToArray(out.data());
  }
  return out;
}
Ambient Compose(VertexKind kind, const double* x, const double* y, bool invert_y) {
  Ambient out{};
  if (kind == VertexKind::kSE2) {
    const SE2 b = SE2::FromArray(y);
    (SE2::FromArray(x) * (invert_y ? b.Inverse() : b)).ToArray(out.data());
  } else {
    const SE3 b = SE3::FromArray(y);
    (SE3::FromArray(x) * (invert_y ? b.Inverse() : b)).ToArray(out.data());
  }
  return out;
}

// One hard constraint: a loop (reference identity) or a path equation.
struct Constraint {
  std::vector<CycleStep> steps;
  Ambient reference{};
};

// The cycle-space problem: edge variables, their priors, the constraints.
class CycleProblem {
 public:
  CycleProblem(const PoseGraph& graph, VertexKind kind) : graph_(graph), kind_(kind) {
    d_ = TangentSize(kind);
    ambient_ = AmbientSize(kind);
  }

  Status Build(const std::vector<Constraint>& constraints, CycleSolverOptions::Start start) {
    const std::vector<Factor>& factors = graph_.factors();
    const int e = static_cast<int>(factors.size());
    values_.assign(static_cast<size_t>(e) * ambient_, 0.0);
    priors_.resize(e);
    for (int k = 0; k < e; ++k) {
      const Factor& factor = factors[k];
      if (start == CycleSolverOptions::Start::kMeasurements) {
        std::copy(factor.measurement.begin(), factor.measurement.end(), Y(k));
      } else {
        const Ambient y = Between(kind_, graph_.FindVertex(factor.vertices[0])->estimate.data(),
                                  graph_.FindVertex(factor.vertices[1])->estimate.data());
        std::copy(y.begin(), y.begin() + ambient_, Y(k));
      }
      priors_[k] = graph_.registry().Find(factor.tag)->make_cost(factor);
    }
    identity_.assign(ambient_, 0.0);
    if (kind_ == VertexKind::kSE3) identity_[6] = 1.0;
    const FactorType* loop_type = graph_.registry().Find(kind_ == VertexKind::kSE2 ? kLoopCycleSE2Tag : kLoopCycleSE3Tag);
    if (loop_type == nullptr) {
      return Status::FailedPrecondition("the graph's registry has no loop-cycle factor (RegisterBuiltinFactors)");
    }
    for (const Constraint& constraint : constraints) {
      Factor loop;
      loop.tag = loop_type->tag;
      for (const CycleStep& step : constraint.steps) loop.vertices.push_back(step.forward ? step.factor : -(step.factor + 1));
      loop.measurement.assign(constraint.reference.begin(), constraint.reference.begin() + ambient_);
      std::unique_ptr<ceres::CostFunction> cost = loop_type->make_cost(loop);
      auto* cycle = dynamic_cast<LoopCycleCost*>(cost.get());
      if (cycle == nullptr) return Status::Internal(std::string(loop_type->tag) + " did not make a LoopCycleCost");
      cost.release();
      cycles_.emplace_back(cycle);
      steps_.push_back(constraint.steps);
    }
    return Status::Ok();
  }

  double* Y(int k) { return values_.data() + static_cast<size_t>(k) * ambient_; }
  std::vector<double>& values() { return values_; }
  int edges() const { return static_cast<int>(priors_.size()); }
  int constraints() const { return static_cast<int>(cycles_.size()); }
  int d() const { return d_; }
  VertexKind kind() const { return kind_; }
  const std::vector<CycleStep>& steps(int l) const { return steps_[l]; }
  ceres::CostFunction* prior(int k) { return priors_[k].get(); }
  LoopCycleCost* cycle(int l) { return cycles_[l].get(); }
  const double* identity() const { return identity_.data(); }

  // Prior residual r_k and its tangent Jacobian J_k (d x d, column-major) at Y_k.
  bool EvaluatePrior(int k, double* residual, double* tangent_jacobian) {
    double ambient_jacobian[6 * 7];
    const double* parameters[2] = {identity_.data(), Y(k)};
    double* jacobians[2] = {nullptr, ambient_jacobian};
    if (!priors_[k]->Evaluate(parameters, residual, tangent_jacobian != nullptr ? jacobians : nullptr)) return false;
    if (tangent_jacobian == nullptr) return true;
    const ConstRowBlock a(ambient_jacobian, d_, ambient_);
    Eigen::Map<Eigen::MatrixXd> out(tangent_jacobian, d_, d_);
    if (kind_ == VertexKind::kSE2) {
      out = a;
    } else {
      Eigen::Matrix<double, 7, 6, Eigen::RowMajor> plus;
      se3_.PlusJacobian(Y(k), plus.data());
      out = a * plus;
    }
    return true;
  }

  // Constraint l's error and (if non-null) tangent Jacobians, one row-major d x d block per step.
  void EvaluateConstraint(int l, double* error, double* jacobians) {
    std::vector<const double*> blocks;
    blocks.reserve(steps_[l].size());
    for (const CycleStep& step : steps_[l]) blocks.push_back(Y(step.factor));
    cycles_[l]->EvaluateTangent(blocks.data(), error, jacobians);
  }

  // Every constraint's error, stacked (constraints() * d); false if one is not finite.
  bool ConstraintErrors(Eigen::VectorXd* errors) {
    errors->resize(static_cast<Eigen::Index>(constraints()) * d_);
    for (int l = 0; l < constraints(); ++l) EvaluateConstraint(l, errors->data() + static_cast<Eigen::Index>(l) * d_, nullptr);
    return std::isfinite(errors->sum());
  }

  double MaxConstraintError() {
    double worst = 0.0;
    Eigen::VectorXd error(d_);
    for (int l = 0; l < constraints(); ++l) {
      EvaluateConstraint(l, error.data(), nullptr);
      worst = std::max(worst, error.cwiseAbs().maxCoeff());
      if (!std::isfinite(error.sum())) return INFINITY;
    }
    return worst;
  }

  double EdgeChi2() {
    double chi2 = 0.0;
    SmallVector r(d_);
    for (int k = 0; k < edges(); ++k) {
      if (!EvaluatePrior(k, r.data(), nullptr)) return INFINITY;
      chi2 += r.squaredNorm();
    }
    return chi2;
  }

  void Plus(int k, const double* delta) {
    double out[kMaxVertexAmbientSize];
    if (kind_ == VertexKind::kSE2) {
      se2_.Plus(Y(k), delta, out);
    } else {
      se3_.Plus(Y(k), delta, out);
    }
    std::copy(out, out + ambient_, Y(k));
  }

  ceres::Manifold* manifold() {
    return kind_ == VertexKind::kSE2 ? static_cast<ceres::Manifold*>(&se2_) : static_cast<ceres::Manifold*>(&se3_);
  }

 private:
  const PoseGraph& graph_;
  VertexKind kind_;
  int d_ = 3, ambient_ = 3;
  std::vector<double> values_;
  std::vector<double> identity_;
  std::vector<std::unique_ptr<ceres::CostFunction>> priors_;
  std::vector<std::unique_ptr<LoopCycleCost>> cycles_;
  std::vector<std::vector<CycleStep>> steps_;
  SE2Manifold se2_;
  SE3Manifold se3_;
};

// out_k += sum_l B_lk^T v_l, B stored per constraint as its steps' row-major d x d blocks.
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
Status SolveLagrange(const CycleSolverOptions& options, CycleProblem* problem, CycleSolverSummary* summary) {
  const int d = problem->d();
  const int e = problem->edges();
  const int c = problem->constraints();
  // Incidence: for each edge, the (constraint, step) pairs through it.
  std::vector<std::vector<std::pair<int, int>>> through(e);
  long long total_steps = 0;
  for (int l = 0; l < c; ++l) {
    const std::vector<CycleStep>& steps = problem->steps(l);
    for (int i = 0; i < static_cast<int>(steps.size()); ++i) through[steps[i].factor].push_back({l, i});
    total_steps += static_cast<long long>(steps.size());
  }
  // The block pattern of the lower triangle of C H^-1 C^T.
  // The work of one C H^-1 C^T: a product per pair of loops through each edge. With the
  // fundamental basis the edges near a BFS root lie on most loops: ~L^2 / 2 blocks (dense).
  double products = 0.0;
  size_t most_shared = 0;
  for (int k = 0; k < e; ++k) {
    const double n = static_cast<double>(through[k].size());
    products += n * (n + 1) / 2;
    most_shared = std::max(most_shared, through[k].size());
  }
  if (products > static_cast<double>(options.max_reduced_products)) {
    char message[512];
    std::snprintf(message, sizeof(message),
                  "cycle space (lagrange): C H^-1 C^T of %d constraints (total length %lld, one edge on %zu of "
                  "them) needs %.3g block products per iteration and up to %.3g stored blocks, above "
                  "max_reduced_products %.3g: too many overlapping loops for cycle space; use the vertex-space "
                  "solver",
                  c, total_steps, most_shared, products, 0.5 * static_cast<double>(c) * (c + 1),
                  static_cast<double>(options.max_reduced_products));
    return Status::FailedPrecondition(message);
  }
  // pair_block lists, edge by edge and pair (a, b <= a) by pair, the block each product adds to.
  // Counting the stored entries (lower triangle) stops, and the solve is refused, as soon as
  // they pass max_reduced_nonzeros, before the whole pattern is built.
  std::unordered_map<uint64_t, int> block_of;
  std::vector<std::pair<int, int>> block_position;
  std::vector<int> pair_block;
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
                  "cycle space (lagrange): C H^-1 C^T of %d constraints (total length %lld, one edge on %zu of "
                  "them) stores more than max_reduced_nonzeros %.3g entries (lower triangle; counting stopped "
                  "there: over %.2g%% of dense): too many overlapping loops for cycle space; use the vertex-space "
                  "solver",
                  c, total_steps, most_shared, options.max_reduced_nonzeros,
                  100.0 * options.max_reduced_nonzeros /
                      (0.5 * static_cast<double>(c) * d * (static_cast<double>(c) * d + 1)));
    return Status::FailedPrecondition(message);
  }

  std::vector<double> jacobians;   // per constraint, its steps' blocks (reused)
  std::vector<std::vector<double>> constraint_jacobians(c);
  Eigen::VectorXd constraint_error(static_cast<Eigen::Index>(c) * d);
  std::vector<Small> j_inverse(e, Small(d, d));
  Eigen::VectorXd unconstrained(static_cast<Eigen::Index>(e) * d);  // u_k = J_k^-1 r_k
  std::vector<double> block_values(block_position.size() * d * d);
  Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>, Eigen::Lower, Eigen::AMDOrdering<int>> ldlt;
  bool analyzed = false;
  double chi2 = problem->EdgeChi2();
  summary->termination = "NO_CONVERGENCE";
  SmallVector r(d);
  Small jk(d, d);
  Eigen::VectorXd prior_residual(static_cast<Eigen::Index>(e) * d);  // r_k
  double nu = 0.0;  // the merit function's penalty weight
  double best_residual = INFINITY;
  int stalled_iterations = 0;
  for (int iteration = 1; iteration <= options.max_iterations; ++iteration) {
    double constraint_l1 = 0.0;  // ||c(x)||_1
    // Linearize the priors.
    for (int k = 0; k < e; ++k) {
      problem->EvaluatePrior(k, r.data(), jk.data());
      prior_residual.segment(static_cast<Eigen::Index>(k) * d, d) = r;
      j_inverse[k] = Eigen::PartialPivLU<Small>(jk).inverse();
      unconstrained.segment(static_cast<Eigen::Index>(k) * d, d) = j_inverse[k] * r;
    }
    // Linearize the constraints and form B = C J^-1 in place.
    for (int l = 0; l < c; ++l) {
      const std::vector<CycleStep>& steps = problem->steps(l);
      constraint_jacobians[l].resize(steps.size() * d * d);
      problem->EvaluateConstraint(l, constraint_error.data() + static_cast<Eigen::Index>(l) * d,
                                  constraint_jacobians[l].data());
      constraint_l1 += constraint_error.segment(static_cast<Eigen::Index>(l) * d, d).lpNorm<1>();
      for (size_t i = 0; i < steps.size(); ++i) {
        RowBlock b(constraint_jacobians[l].data() + i * d * d, d, d);
        const Small cl = b;
        // rhs contribution uses C (before scaling): rhs_l = c_l - sum C_li u_k.
        constraint_error.segment(static_cast<Eigen::Index>(l) * d, d) -=
            cl * unconstrained.segment(static_cast<Eigen::Index>(steps[i].factor) * d, d);
        b = cl * j_inverse[steps[i].factor];
      }
    }
    // C H^-1 C^T = B B^T.
    // A loop or path repeats no edge, so it meets an edge at most once: each (a, b) pair of an
    // edge is one product, the diagonal (a == b) included once.
    std::fill(block_values.begin(), block_values.end(), 0.0);
    size_t pair = 0;
    for (int k = 0; k < e; ++k) {
      for (size_t a = 0; a < through[k].size(); ++a) {
        for (size_t b = 0; b <= a; ++b, ++pair) {
          auto [l, i] = through[k][a];
          auto [m, j] = through[k][b];
          if (l < m) {
            std::swap(l, m);
            std::swap(i, j);
          }
          Eigen::Map<Eigen::MatrixXd> block(block_values.data() + static_cast<size_t>(pair_block[pair]) * d * d, d, d);
          const ConstRowBlock bl(constraint_jacobians[l].data() + static_cast<size_t>(i) * d * d, d, d);
          const ConstRowBlock bm(constraint_jacobians[m].data() + static_cast<size_t>(j) * d * d, d, d);
          block.noalias() += bl * bm.transpose();
        }
      }
    }
    std::vector<Eigen::Triplet<double>> triplets;
    triplets.reserve(block_values.size());
    for (size_t p = 0; p < block_position.size(); ++p) {
      const auto [l, m] = block_position[p];
      for (int col = 0; col < d; ++col) {
        for (int row = 0; row < d; ++row) {
          if (l == m && row < col) continue;
          triplets.emplace_back(l * d + row, m * d + col, block_values[p * d * d + col * d + row]);
        }
      }
    }
    Eigen::SparseMatrix<double> reduced(static_cast<Eigen::Index>(c) * d, static_cast<Eigen::Index>(c) * d);
    reduced.setFromTriplets(triplets.begin(), triplets.end());
    Eigen::VectorXd lambda;
    if (c > 0) {
      if (!analyzed) {
        ldlt.analyzePattern(reduced);
        analyzed = true;
      }
      ldlt.factorize(reduced);
      if (ldlt.info() != Eigen::Success) {
        summary->termination = "FAILURE";
        break;
      }
      lambda = ldlt.solve(constraint_error);
    }
    // d_k = -J_k^-1 (r_k + sum_l B_lk^T lambda_l), so J_k d_k = -(r_k + (B^T lambda)_k).
    std::vector<SmallVector> bt_lambda(e, SmallVector::Zero(d));
    AddBTransposeTimes(*problem, constraint_jacobians, lambda, &bt_lambda);
    std::vector<SmallVector> delta(e);
    double step_norm = 0.0, slope = 0.0;  // slope: g^T d of f = chi2 / 2, g_k = J_k^T r_k
    for (int k = 0; k < e; ++k) {
      const auto rk = prior_residual.segment(static_cast<Eigen::Index>(k) * d, d);
      delta[k] = -(unconstrained.segment(static_cast<Eigen::Index>(k) * d, d) + j_inverse[k] * bt_lambda[k]);
      step_norm = std::max(step_norm, delta[k].cwiseAbs().maxCoeff());
      slope -= rk.dot(rk + bt_lambda[k]);
    }
    summary->iterations = iteration;
    if (!std::isfinite(step_norm) || !std::isfinite(slope) || (c > 0 && !std::isfinite(lambda.sum()))) {
      summary->termination = "FAILURE";
      break;
    }
    double new_chi2 = 0.0, residual = 0.0;
    if (!options.line_search) {
      const std::vector<double> start = problem->values();
      for (int k = 0; k < e; ++k) problem->Plus(k, delta[k].data());
      new_chi2 = problem->EdgeChi2();
      residual = problem->MaxConstraintError();
      if (!std::isfinite(new_chi2) || !std::isfinite(residual)) problem->values() = start;  // FAILURE below
    } else {
      // l1 exact-penalty merit phi = chi2 / 2 + nu ||c||_1 with nu >= 1.1 ||lambda||_inf (never
      // decreased), so the step is a descent direction: D = g^T d - nu ||c||_1 <= -|J d|^2 - (nu -
      // ||lambda||_inf) ||c||_1. Armijo backtracking on D; a rejected full step first tries the
      // second-order correction d + d2, d2 = -H^-1 C^T (C H^-1 C^T)^-1 c(x + d) (same factorization),
      // which avoids the Maratos effect (full steps rejected near the optimum because of the loops'
      // curvature). A 1e-13 relative slack on phi so round-off at the optimum does not fail the search.
      const double lambda_max = c > 0 ? lambda.cwiseAbs().maxCoeff() : 0.0;
      nu = std::max(nu, 1.1 * lambda_max);
      const double phi0 = 0.5 * chi2 + nu * constraint_l1;
      const double derivative = std::min(slope - nu * constraint_l1, 0.0);
      const double slack = 1e-13 * std::abs(phi0);
      const std::vector<double> start = problem->values();
      Eigen::VectorXd errors;
      // Sets Y = start (+) alpha d (+) correction and returns phi there (infinity if not finite).
      auto merit_at = [&](double alpha, const std::vector<SmallVector>* correction, double* trial_chi2) {
        ++summary->merit_evaluations;
        const Clock::time_point trial_start = Clock::now();
        problem->values() = start;
        for (int k = 0; k < e; ++k) {
          const SmallVector step = alpha * delta[k];
          problem->Plus(k, step.data());
          if (correction != nullptr) problem->Plus(k, (*correction)[k].data());
        }
        *trial_chi2 = problem->EdgeChi2();
        const bool finite = std::isfinite(*trial_chi2) && problem->ConstraintErrors(&errors);
        summary->line_search_seconds += Since(trial_start);
        return finite ? 0.5 * *trial_chi2 + nu * errors.lpNorm<1>() : double{INFINITY};
      };
      double alpha = 1.0;
      bool accepted = false;
      const double phi_full = merit_at(1.0, nullptr, &new_chi2);
      if (phi_full <= phi0 + 1e-4 * derivative + slack) {
        accepted = true;
      } else if (c > 0 && std::isfinite(phi_full)) {
        // errors holds c(x + d).
        const Eigen::VectorXd mu = ldlt.solve(errors);
        std::vector<SmallVector> correction(e, SmallVector::Zero(d));
        AddBTransposeTimes(*problem, constraint_jacobians, mu, &correction);
        for (int k = 0; k < e; ++k) correction[k] = -(j_inverse[k] * correction[k]);
        if (merit_at(1.0, &correction, &new_chi2) <= phi0 + 1e-4 * derivative + slack) {
          accepted = true;
          ++summary->second_order_corrections;
        }
      }
      while (!accepted && alpha > 1e-10) {
        alpha *= 0.5;
        ++summary->line_search_steps;
        accepted = merit_at(alpha, nullptr, &new_chi2) <= phi0 + 1e-4 * alpha * derivative + slack;
      }
      if (!accepted) {
        problem->values() = start;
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
    VLOG(1) << "cycle lagrange " << iteration << ": chi2 " << chi2 << " max loop error " << residual;
    const bool flat = change <= options.function_tolerance * std::max(chi2, 1e-300) || step_norm < 1e-15;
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

// (b) Augmented Lagrangian: round t minimizes, with Ceres on the edge manifolds,
//   sum_k |r_k|^2 + sum_l mu |c_l + lambda_l / mu|^2
// then lambda_l += mu c_l; mu grows 10x when the worst loop error fell by less than 4x.
void SolveAugmentedLagrangian(const CycleSolverOptions& options, CycleProblem* problem,
                              CycleSolverSummary* summary) {
  const int d = problem->d();
  const int e = problem->edges();
  const int c = problem->constraints();
  ceres::Problem::Options problem_options;
  problem_options.manifold_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
  problem_options.cost_function_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;  // the CycleProblem owns them
  ceres::Problem ceres_problem(problem_options);
  std::vector<double> identity(problem->identity(), problem->identity() + AmbientSize(problem->kind()));
  ceres_problem.AddParameterBlock(identity.data(), static_cast<int>(identity.size()));
  ceres_problem.SetParameterBlockConstant(identity.data());
  for (int k = 0; k < e; ++k) {
    ceres_problem.AddParameterBlock(problem->Y(k), AmbientSize(problem->kind()), problem->manifold());
    ceres_problem.AddResidualBlock(problem->prior(k), nullptr, identity.data(), problem->Y(k));
  }
  std::vector<LoopCycleCost*> cycles;
  for (int l = 0; l < c; ++l) {
    std::vector<double*> blocks;
    for (const CycleStep& step : problem->steps(l)) blocks.push_back(problem->Y(step.factor));
    LoopCycleCost* cycle = problem->cycle(l);
    cycles.push_back(cycle);
    ceres_problem.AddResidualBlock(cycle, nullptr, blocks);
  }
  ceres::Solver::Options solver_options;
  solver_options.minimizer_type = ceres::TRUST_REGION;
  // A loop's factor couples all its edges: J^T J holds a dense block per loop, so long loops
  // make the sparse Cholesky fill quadratically; past ~4e6 coupled entries use CGNR (no J^T J).
  long long coupled = 0;
  for (int l = 0; l < c; ++l) {
    const long long n = static_cast<long long>(problem->steps(l).size()) * d;
    coupled += n * n;
  }
  solver_options.linear_solver_type = coupled > 4'000'000 ? ceres::CGNR : ceres::SPARSE_NORMAL_CHOLESKY;
  solver_options.max_num_iterations = options.max_inner_iterations;
  solver_options.function_tolerance = 1e-14;
  solver_options.gradient_tolerance = 1e-14;
  solver_options.parameter_tolerance = 1e-14;
  solver_options.initial_trust_region_radius = 1e10;
  solver_options.logging_type = ceres::SILENT;
  // Penalty in the units of the priors' whitening: start at the mean information diagonal.
  double mu = 1.0;
  {
    // mean whitened scale: sum of squared sqrt-information entries ~ information trace.
    Eigen::VectorXd r(d);
    Eigen::MatrixXd j(d, d);
    double trace = 0.0;
    for (int k = 0; k < e; ++k) {
      problem->EvaluatePrior(k, r.data(), j.data());
      trace += (j.transpose() * j).trace() / d;
    }
    if (e > 0) mu = trace / e;
  }
  std::vector<Eigen::VectorXd> lambda(c, Eigen::VectorXd::Zero(d));
  double previous_residual = INFINITY;
  double previous_chi2 = problem->EdgeChi2();
  summary->termination = "NO_CONVERGENCE";
  Eigen::VectorXd error(d);
  for (int round = 1; round <= options.max_iterations; ++round) {
    for (int l = 0; l < c; ++l) cycles[l]->SetPenalty(std::sqrt(mu), lambda[l] / mu);
    ceres::Solver::Summary inner;
    ceres::Solve(solver_options, &ceres_problem, &inner);
    summary->inner_iterations += static_cast<int>(inner.iterations.size()) - 1;
    summary->iterations = round;
    double residual = 0.0;
    for (int l = 0; l < c; ++l) {
      problem->EvaluateConstraint(l, error.data(), nullptr);
      residual = std::max(residual, error.cwiseAbs().maxCoeff());
      lambda[l] += mu * error;
    }
    // The edge priors were moved into Ceres: chi2 = 2 * cost minus the penalty terms.
    double chi2 = 0.0;
    {
      ceres::Problem::EvaluateOptions evaluate;
      std::vector<ceres::ResidualBlockId> ids;
      ceres_problem.GetResidualBlocks(&ids);
      ids.resize(e);  // priors were added first
      evaluate.residual_blocks = ids;
      double cost = 0.0;
      ceres_problem.Evaluate(evaluate, &cost, nullptr, nullptr, nullptr);
      chi2 = 2.0 * cost;
    }
    if (!std::isfinite(residual) || !std::isfinite(chi2)) {
      summary->termination = "FAILURE";
      break;
    }
    VLOG(1) << "cycle augmented lagrangian " << round << ": chi2 " << chi2 << " max loop error " << residual
            << " mu " << mu;
    const double change = std::abs(chi2 - previous_chi2);
    previous_chi2 = chi2;
    summary->edge_chi2 = chi2;
    if (residual <= options.constraint_tolerance && change <= 1e-9 * std::max(chi2, 1e-300)) {
      summary->termination = "CONVERGENCE";
      break;
    }
    if (residual > 0.25 * previous_residual) mu *= 10.0;
    previous_residual = residual;
  }
  for (LoopCycleCost* cycle : cycles) cycle->SetPenalty(1.0, Eigen::VectorXd::Zero(d));
}

Status CheckGraph(const PoseGraph& graph, VertexKind* kind) {
  if (graph.vertices().empty()) return Status::InvalidArgument("cycle-space solver: the graph is empty");
  CAIRN_RETURN_IF_ERROR(CheckPoseVertices(graph, "the cycle-space solver"));
  bool have_kind = false;
  for (size_t f = 0; f < graph.factors().size(); ++f) {
    const Factor& factor = graph.factors()[f];
    const std::string where = "cycle-space solver: factor " + std::to_string(f) + " (" + factor.tag + ")";
    if (factor.tag != kRelativePoseSE2Tag && factor.tag != kRelativePoseSE3Tag) {
      return Status::FailedPrecondition(
          where + ": only the relative-pose factors EDGE_SE2 / EDGE_SE3:QUAT have a relative-pose variable and "
                  "a loop equation; absolute priors and custom factors need the vertex-space solver (lm|gn|dogleg)");
    }
    if (factor.robust.type != RobustKernel::Type::kNone) {
      return Status::FailedPrecondition(where + " has a robust kernel; the cycle-space solver minimizes plain chi2");
    }
    const VertexKind this_kind = factor.tag == kRelativePoseSE2Tag ? VertexKind::kSE2 : VertexKind::kSE3;
    if (have_kind && this_kind != *kind) {
      return Status::FailedPrecondition("cycle-space solver: the graph mixes SE2 and SE3 factors");
    }
    *kind = this_kind;
    have_kind = true;
  }
  if (!have_kind) (void)PoseKindOfTag(graph.vertices().front().tag, kind);
  return Status::Ok();
}

}  // namespace

Status CycleSolverOptions::Validate() const {
  if (max_iterations < 1) return Status::InvalidArgument("cycle solver max_iterations must be >= 1");
  if (!(max_reduced_nonzeros >= 1)) return Status::InvalidArgument("cycle solver max_reduced_nonzeros must be >= 1");
  if (!(max_reduced_products >= 1)) return Status::InvalidArgument("cycle solver max_reduced_products must be >= 1");
  if (max_inner_iterations < 1) return Status::InvalidArgument("cycle solver max_inner_iterations must be >= 1");
  if (!(stall_tolerance > 0.0) || !std::isfinite(stall_tolerance)) {
    return Status::InvalidArgument("cycle solver stall_tolerance must be positive and finite");
  }
  if (!(constraint_tolerance > 0.0) || !std::isfinite(constraint_tolerance)) {
    return Status::InvalidArgument("cycle solver constraint_tolerance must be positive and finite");
  }
  if (!(function_tolerance >= 0.0) || !std::isfinite(function_tolerance)) {
    return Status::InvalidArgument("cycle solver function_tolerance must be >= 0 and finite");
  }
  return Status::Ok();
}

Status ParseCycleMethod(const std::string& name, CycleSolverOptions::Method* method) {
  if (name == "lagrange") {
    *method = CycleSolverOptions::Method::kLagrange;
  } else if (name == "augmented_lagrangian") {
    *method = CycleSolverOptions::Method::kAugmentedLagrangian;
  } else {
    return Status::InvalidArgument("unknown cycle method '" + name + "' (lagrange, augmented_lagrangian)");
  }
  return Status::Ok();
}

const char* CycleMethodName(CycleSolverOptions::Method method) {
  return method == CycleSolverOptions::Method::kLagrange ? "lagrange" : "augmented_lagrangian";
}

Status OptimizeCycleSpace(PoseGraph* graph, const CycleSolverOptions& options, CycleSolverSummary* summary) {
  const Clock::time_point start = Clock::now();
  CAIRN_RETURN_IF_ERROR(options.Validate());
  VertexKind kind = VertexKind::kSE2;
  CAIRN_RETURN_IF_ERROR(CheckGraph(*graph, &kind));
  CycleSolverSummary out;
  out.vertices = static_cast<int>(graph->vertices().size());
  out.edges = static_cast<int>(graph->factors().size());
  CAIRN_RETURN_IF_ERROR(ComputeChi2(*graph, &out.initial_chi2));
  CycleBasis basis;
  CAIRN_RETURN_IF_ERROR(BuildCycleBasis(*graph, &basis, options.basis));
  out.basis_seconds = Since(start);
  out.components = static_cast<int>(basis.roots.size());
  out.loops = static_cast<int>(basis.loops.size());
  const std::vector<Vertex>& vertices = graph->vertices();
  std::vector<Constraint> constraints;
  for (const std::vector<CycleStep>& loop : basis.loops) {
    Constraint constraint;
    constraint.steps = loop;
    if (kind == VertexKind::kSE3) constraint.reference[6] = 1.0;  // identity (SE2: all zero)
    constraints.push_back(std::move(constraint));
  }
  // Path equations: the given ones, then FIX'd vertices that are not their component's root.
  std::vector<PathEquation> paths = options.path_equations;
  for (size_t i = 0; i < vertices.size(); ++i) {
    const int c = basis.component[i];
    if (!vertices[i].fixed || c < 0 || basis.roots[c] == static_cast<int>(i)) continue;
    PathEquation fixed;
    fixed.from = vertices[basis.roots[c]].id;
    fixed.to = vertices[i].id;
    fixed.reference = Between(kind, vertices[basis.roots[c]].estimate.data(), vertices[i].estimate.data());
    paths.push_back(fixed);
  }
  // Path equations joining vertices already joined by other path equations (a cycle of them,
  // e.g. a duplicate, or one between two FIX'd vertices) are implied or contradictory, and make
  // C H^-1 C^T singular: refused. Union-find over their end vertices.
  std::vector<int> joined(vertices.size());
  for (size_t i = 0; i < joined.size(); ++i) joined[i] = static_cast<int>(i);
  auto find = [&joined](int i) {
    while (joined[i] != i) i = joined[i] = joined[joined[i]];
    return i;
  };
  for (size_t p = 0; p < paths.size(); ++p) {
    const PathEquation& path = paths[p];
    const std::string where = "path equation " + std::to_string(p) + " (" + std::to_string(path.from) + " -> " +
                              std::to_string(path.to) + ")";
    const int from = graph->VertexIndex(path.from), to = graph->VertexIndex(path.to);
    if (from < 0 || to < 0) return Status::InvalidArgument(where + ": no such vertex");
    if (from == to) return Status::InvalidArgument(where + ": joins a vertex to itself");
    if (find(from) == find(to)) {
      return Status::InvalidArgument(where + ": its vertices are already joined by other path equations (given "
                                             "ones or FIX'd vertices): implied or contradictory");
    }
    joined[find(from)] = find(to);
    if (!IsPoseOfKind(vertices[from], kind) || !IsPoseOfKind(vertices[to], kind)) {
      return Status::InvalidArgument(where + ": vertex kind is not the graph's");
    }
    Constraint constraint;
    if (!basis.TreePath(from, to, &constraint.steps)) {
      return Status::InvalidArgument(where + ": the vertices are not connected by relative-pose factors");
    }
    constraint.reference = path.reference;
    for (int i = 0; i < AmbientSize(kind); ++i) {
      if (!std::isfinite(path.reference[i])) return Status::InvalidArgument(where + ": reference is not finite");
    }
    if (kind == VertexKind::kSE3) {
      Eigen::Map<Eigen::Vector4d> q(constraint.reference.data() + 3);
      const double norm = q.norm();
      if (!(norm > 1e-12)) return Status::InvalidArgument(where + ": reference quaternion is zero");
      q /= norm;
    }
    constraints.push_back(std::move(constraint));
  }
  out.path_equations = static_cast<int>(paths.size());
  for (const Constraint& constraint : constraints) out.loop_steps += static_cast<long long>(constraint.steps.size());

  CycleProblem problem(*graph, kind);
  CAIRN_RETURN_IF_ERROR(problem.Build(constraints, options.start));
  const Clock::time_point solve_start = Clock::now();
  if (options.method == CycleSolverOptions::Method::kLagrange) {
    CAIRN_RETURN_IF_ERROR(SolveLagrange(options, &problem, &out));
    out.edge_chi2 = problem.EdgeChi2();
  } else {
    SolveAugmentedLagrangian(options, &problem, &out);
  }
  out.max_loop_residual = problem.MaxConstraintError();
  out.solve_seconds = Since(solve_start);
  out.converged = out.termination == "CONVERGENCE";

  // Absolute poses along the forest: X_child = X_parent * Y (tree factor parent -> child) or
  // X_parent * Y^-1 (child -> parent). Roots keep theirs; FIX'd vertices are not written.
  std::vector<Ambient> pose(vertices.size());
  for (size_t i = 0; i < vertices.size(); ++i) pose[i] = vertices[i].estimate;
  for (int index : basis.bfs_order) {
    const int parent = basis.parent_vertex[index];
    if (parent < 0) continue;
    pose[index] = Compose(kind, pose[parent].data(), problem.Y(basis.parent_factor[index]), basis.up_is_forward[index]);
  }
  // Nothing is written unless every pose is finite (a failed solve can leave NaN edges).
  for (int index : basis.bfs_order) {
    for (int k = 0; k < AmbientSize(kind); ++k) {
      if (!std::isfinite(pose[index][k])) {
        return Status::Internal("cycle-space solver (" + out.termination + "): vertex " +
                                std::to_string(vertices[index].id) + " recovered a non-finite pose; graph unchanged");
      }
    }
  }
  for (int index : basis.bfs_order) {
    if (vertices[index].fixed || basis.parent_vertex[index] < 0) continue;
    CAIRN_RETURN_IF_ERROR(graph->SetEstimate(vertices[index].id, pose[index].data()));
  }
  CAIRN_RETURN_IF_ERROR(ComputeChi2(*graph, &out.final_chi2));
  out.total_seconds = Since(start);
  *summary = std::move(out);
  return Status::Ok();
}

}  // namespace cairn
