#include "local_solver.h"

#include <algorithm>
#include <cmath>
#include <string>

#include <ceres/manifold.h>
#include <glog/logging.h>
#include <Eigen/Cholesky>
#include <Eigen/SparseCholesky>
#include <Eigen/SparseCore>

#include "cairn/core/factor_registry.h"
#include "cairn/core/pose.h"

namespace cairn {
namespace internal {
namespace {

// Problems with at most this many tangent variables use a dense LLT: a coarse edge's union of
// two 2-hop groups is 10-50 poses, where a dense factorization beats the sparse bookkeeping
// (AMD ordering, permutation, simplicial factorization). Measured on w10000's online replay
// (thread CPU time, 6000 steps, three alternating runs on a loaded machine): 150 instead of 60
// took 8-13% less per step in two runs, 8% more in the third (noise of the machine).
constexpr int kMaxDenseSize = 150;

using RowMajor = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

// Ambient-to-tangent map (AmbientSize x TangentSize) at x.
template <typename Matrix>
void PlusJacobian(VertexKind kind, const double* x, Matrix* p) {
  if (kind == VertexKind::kSE2) {
    p->setIdentity(3, 3);
    return;
  }
  static const ceres::EigenQuaternionManifold quaternion;
  p->setZero(7, 6);
  p->template topLeftCorner<3, 3>().setIdentity();
  double jq[12];
  quaternion.PlusJacobian(x + 3, jq);
  for (int r = 0; r < 4; ++r) {
    for (int c = 0; c < 3; ++c) (*p)(3 + r, 3 + c) = jq[3 * r + c];
  }
}

// The linear system J^T W J dx = -J^T W r over the free variables (W: each factor's robust
// weight rho'(|r|^2), 1 without a kernel).
struct Linearization {
  int size = 0;
  bool dense = true;
  Eigen::MatrixXd dense_h;
  Eigen::SparseMatrix<double> sparse_h;
  Eigen::VectorXd gradient;
  double chi2 = 0.0;
  bool per_factor = false;          // set by the caller: fill factor_chi2
  std::vector<double> factor_chi2;  // per factor of the problem, when per_factor
};

// One factor's residual r and tangent Jacobians J_b (residuals x T per block b), evaluated at the
// problem's poses with fixed-size Eigen blocks: R residuals (R = T for relative-pose factors and
// pose priors, the hot path; Dynamic up to kMaxFactorErrorSize otherwise), tangent size T and
// ambient size A of the vertex kind (SE2: 3/3, SE3: 6/7). `emit(i, j, H_ij)` receives
// w J_i^T J_j for every pair of free blocks and `gradient(i, g)` w J_i^T r (w the factor's robust
// weight, 1 without a kernel), *chi2 the factor's chi2 (rho(|r|^2) with a kernel); returns false
// if the cost function fails, *finite false if the residual is not finite.
template <int T, int A, int R>
struct FactorKernel {
  using Residual = Eigen::Matrix<double, R, 1, 0, R == Eigen::Dynamic ? kMaxFactorErrorSize : R, 1>;
  using Ambient = Eigen::Matrix<double, R, A, Eigen::RowMajor,
                                R == Eigen::Dynamic ? kMaxFactorErrorSize : R, A>;
  using Tangent = Eigen::Matrix<double, R, T, 0, R == Eigen::Dynamic ? kMaxFactorErrorSize : R, T>;

  // Per-block buffers, kept across the factors of one linearization.
  struct Scratch {
    std::vector<const double*> params;
    std::vector<double*> jacobian_ptrs;
    std::vector<Ambient> ambient;
    std::vector<Tangent> tangent;
  };

  template <typename Emit, typename Gradient>
  static bool Run(const LocalProblem& problem, const LocalFactor& factor,
                  const std::vector<int>& free_index, Scratch* scratch, double* chi2, bool* finite,
                  const Emit& emit, const Gradient& gradient) {
    const int blocks = static_cast<int>(factor.variables.size());
    const int r = factor.cost->num_residuals();
    std::vector<const double*>& params = scratch->params;
    std::vector<double*>& jacobian_ptrs = scratch->jacobian_ptrs;
    std::vector<Ambient>& ambient = scratch->ambient;
    std::vector<Tangent>& tangent = scratch->tangent;
    params.resize(blocks);
    jacobian_ptrs.assign(blocks, nullptr);
    if (static_cast<int>(ambient.size()) < blocks) {
      ambient.resize(blocks);
      tangent.resize(blocks);
    }
    Residual residual(r);
    bool any_free = false;
    for (int b = 0; b < blocks; ++b) {
      const int v = factor.variables[b];
      params[b] = problem.poses[v];
      if (free_index[v] >= 0) {
        ambient[b].resize(r, A);
        jacobian_ptrs[b] = ambient[b].data();
        any_free = true;
      }
    }
    if (!factor.cost->Evaluate(params.data(), residual.data(),
                               any_free ? jacobian_ptrs.data() : nullptr)) {
      return false;
    }
    *finite = residual.allFinite();
    if (!*finite) return true;
    *chi2 = residual.squaredNorm();
    double weight = 1.0;  // a robust kernel's rho'(|r|^2), the factor's weight in this step
    if (factor.loss != nullptr) {
      double rho[3];
      factor.loss->Evaluate(*chi2, rho);
      *chi2 = rho[0];
      weight = rho[1];
    }
    if (!any_free) return true;
    for (int b = 0; b < blocks; ++b) {
      if (jacobian_ptrs[b] == nullptr) continue;
      if constexpr (A == T) {
        tangent[b] = ambient[b];  // SE2: the angle manifold's plus Jacobian is the identity
      } else {
        // SE3: translation block as is; quaternion block times Ceres' EigenQuaternionManifold
        // PlusJacobian (4 x 3, row-major).
        static const ceres::EigenQuaternionManifold quaternion;
        Eigen::Matrix<double, 4, 3, Eigen::RowMajor> jq;
        quaternion.PlusJacobian(params[b] + 3, jq.data());
        tangent[b].resize(r, T);
        tangent[b].template leftCols<3>() = ambient[b].template leftCols<3>();
        tangent[b].template rightCols<3>().noalias() = ambient[b].template rightCols<4>() * jq;
      }
    }
    Eigen::Matrix<double, T, T> block;
    for (int i = 0; i < blocks; ++i) {
      if (jacobian_ptrs[i] == nullptr) continue;
      Eigen::Matrix<double, T, 1> g = tangent[i].transpose() * residual;
      if (weight != 1.0) g *= weight;
      gradient(i, g);
      for (int j = 0; j < blocks; ++j) {
        if (jacobian_ptrs[j] == nullptr) continue;
        block.noalias() = tangent[i].transpose() * tangent[j];
        if (weight != 1.0) block *= weight;
        emit(i, j, block);
      }
    }
    return true;
  }
};

// Each triplet's index in the values of `h` (built from `triplets`), in emission order.
void FindValueSlots(const std::vector<Eigen::Triplet<double>>& triplets,
                    const Eigen::SparseMatrix<double>& h, std::vector<int>* slots) {
  std::vector<int>& out_slots = *slots;
  out_slots.resize(triplets.size());
  const int* outer = h.outerIndexPtr();
  const int* inner = h.innerIndexPtr();
  for (size_t k = 0; k < triplets.size(); ++k) {  // column-major: column = col(), row = inner
    const int* begin = inner + outer[triplets[k].col()];
    const int* end = inner + outer[triplets[k].col() + 1];
    const int* found = std::lower_bound(begin, end, triplets[k].row());
    CHECK(found != end && *found == triplets[k].row());
    out_slots[k] = static_cast<int>(found - inner);
  }
}

// With `slots` empty, a sparse Hessian is built from triplets and *slots receives each
// triplet's value index (emission order; duplicates share an entry). With `slots` non-empty
// (from an earlier call on the same problem and free set), the
// sparse Hessian keeps out->sparse_h's pattern and each upper-triangle entry is added straight
// into its value slot, in the order the triplets were emitted: no triplet sort per iteration.
template <int T, int A>
Status LinearizeKind(const LocalProblem& problem, const std::vector<int>& free_index, int num_free,
                     Linearization* out, std::vector<int>* slots) {
  out->size = num_free * T;
  out->dense = out->size <= kMaxDenseSize;
  out->gradient.setZero(out->size);
  out->chi2 = 0.0;
  if (out->dense) out->dense_h.setZero(out->size, out->size);
  // Upper triangle only (SimplicialLLT<..., Upper>); the buffer keeps its capacity across calls
  // (page faults on fresh large buffers dominated the sparse path).
  thread_local std::vector<Eigen::Triplet<double>> triplets;
  triplets.clear();
  const bool reuse = !out->dense && slots != nullptr && !slots->empty();
  double* values = nullptr;
  size_t next_slot = 0;
  if (reuse) {
    CHECK_EQ(out->sparse_h.rows(), out->size);
    std::fill(out->sparse_h.valuePtr(), out->sparse_h.valuePtr() + out->sparse_h.nonZeros(), 0.0);
    values = out->sparse_h.valuePtr();
  }
  const int* slot = reuse ? slots->data() : nullptr;
  if (out->per_factor) out->factor_chi2.resize(problem.factors.size());
  typename FactorKernel<T, A, T>::Scratch fixed_scratch;
  typename FactorKernel<T, A, Eigen::Dynamic>::Scratch dynamic_scratch;
  for (size_t f = 0; f < problem.factors.size(); ++f) {
    const LocalFactor& factor = problem.factors[f];
    const std::vector<int>& vars = factor.variables;
    auto gradient = [&](int i, const Eigen::Matrix<double, T, 1>& g) {
      out->gradient.template segment<T>(free_index[vars[i]] * T) += g;
    };
    auto emit = [&](int i, int j, const Eigen::Matrix<double, T, T>& block) {
      const int row = free_index[vars[i]] * T;
      const int col = free_index[vars[j]] * T;
      if (out->dense) {
        out->dense_h.template block<T, T>(row, col) += block;
        return;
      }
      if (row > col) return;  // its transpose is the (j, i) block
      for (int rr = 0; rr < T; ++rr) {
        for (int cc = row == col ? rr : 0; cc < T; ++cc) {
          if (reuse) {
            values[*slot++] += block(rr, cc);
          } else {
            triplets.emplace_back(row + rr, col + cc, block(rr, cc));
          }
        }
      }
    };
    bool finite = true;
    double chi2 = 0.0;
    const bool evaluated =
        factor.cost->num_residuals() == T
            ? FactorKernel<T, A, T>::Run(problem, factor, free_index, &fixed_scratch, &chi2,
                                         &finite, emit, gradient)
            : FactorKernel<T, A, Eigen::Dynamic>::Run(problem, factor, free_index, &dynamic_scratch,
                                                      &chi2, &finite, emit, gradient);
    if (!evaluated) return Status::Internal("a cost function failed to evaluate");
    if (!finite) return Status::Internal("a residual is not finite");
    out->chi2 += chi2;
    if (out->per_factor) out->factor_chi2[f] = chi2;
  }
  next_slot = reuse ? static_cast<size_t>(slot - slots->data()) : 0;
  if (reuse) {
    CHECK_EQ(next_slot, slots->size());
  } else if (!out->dense) {
    out->sparse_h.resize(out->size, out->size);
    out->sparse_h.setFromTriplets(triplets.begin(), triplets.end());
    if (slots != nullptr) FindValueSlots(triplets, out->sparse_h, slots);
  }
  return Status::Ok();
}

Status Linearize(const LocalProblem& problem, const std::vector<int>& free_index, int num_free,
                 Linearization* out, std::vector<int>* slots = nullptr) {
  return problem.kind == VertexKind::kSE2
             ? LinearizeKind<3, 3>(problem, free_index, num_free, out, slots)
             : LinearizeKind<6, 7>(problem, free_index, num_free, out, slots);
}

// Free variable numbering: -1 for held ones.
int NumberFree(const LocalProblem& problem, std::vector<int>* free_index) {
  free_index->assign(problem.poses.size(), -1);
  int n = 0;
  for (size_t v = 0; v < problem.poses.size(); ++v) {
    if (!problem.held[v]) (*free_index)[v] = n++;
  }
  return n;
}

using SparseLLT = Eigen::SimplicialLLT<Eigen::SparseMatrix<double>, Eigen::Upper>;

// Solves H x = rhs (columns), or fails if H is not positive definite. A sparse system reuses
// `*sparse_llt`'s symbolic analysis (AMD ordering, elimination tree) when `*analyzed`: every
// linearization of one problem has the same pattern (setFromTriplets keeps explicit zeros), so
// one Gauss-Newton run analyzes once and only factorizes per iteration.
Status SolveNormal(const Linearization& lin, const Eigen::MatrixXd& rhs, Eigen::MatrixXd* x,
                   SparseLLT* sparse_llt = nullptr, bool* analyzed = nullptr) {
  if (lin.dense) {
    Eigen::LLT<Eigen::MatrixXd> llt(lin.dense_h);
    if (llt.info() != Eigen::Success) {
      return Status::FailedPrecondition("singular normal equations (a free direction)");
    }
    *x = llt.solve(rhs);
  } else {
    SparseLLT local;
    SparseLLT& llt = sparse_llt != nullptr ? *sparse_llt : local;
    if (analyzed == nullptr || !*analyzed) {
      llt.analyzePattern(lin.sparse_h);
      if (analyzed != nullptr) *analyzed = true;
    }
    llt.factorize(lin.sparse_h);
    if (llt.info() != Eigen::Success) {
      return Status::FailedPrecondition("singular normal equations (a free direction)");
    }
    *x = llt.solve(rhs);
  }
  if (!x->allFinite())
    return Status::FailedPrecondition("singular normal equations (non-finite step)");
  return Status::Ok();
}

}  // namespace

void ManifoldPlus(VertexKind kind, double* x, const double* delta) {
  if (kind == VertexKind::kSE2) {
    x[0] += delta[0];
    x[1] += delta[1];
    x[2] = WrapAngle(x[2] + delta[2]);
    return;
  }
  static const ceres::EigenQuaternionManifold quaternion;
  for (int i = 0; i < 3; ++i) x[i] += delta[i];
  double q[4];
  quaternion.Plus(x + 3, delta + 3, q);
  const double norm = std::sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]);
  for (int i = 0; i < 4; ++i) x[3 + i] = q[i] / norm;
}

double LocalFactorChi2(const LocalProblem& problem, int factor_index) {
  const LocalFactor& factor = problem.factors[factor_index];
  thread_local std::vector<const double*> params;
  params.clear();
  for (int v : factor.variables) params.push_back(problem.poses[v]);
  Eigen::Matrix<double, Eigen::Dynamic, 1, 0, kMaxFactorErrorSize, 1> residual(
      factor.cost->num_residuals());
  if (!factor.cost->Evaluate(params.data(), residual.data(), nullptr)) return 0.0;
  if (factor.loss == nullptr) return residual.squaredNorm();
  double rho[3];
  factor.loss->Evaluate(residual.squaredNorm(), rho);
  return rho[0];
}

double LocalChi2(const LocalProblem& problem) {
  double chi2 = 0.0;
  for (size_t f = 0; f < problem.factors.size(); ++f)
    chi2 += LocalFactorChi2(problem, static_cast<int>(f));
  return chi2;
}

struct GaussNewtonCache::State {
  uint64_t key = 0;
  int size = -1;  // tangent variables of the cached structure
  size_t factors = 0;
  std::vector<int> slots;
  Eigen::SparseMatrix<double> pattern;
  SparseLLT llt;  // analyzed on `pattern`
};

GaussNewtonCache::GaussNewtonCache() = default;
GaussNewtonCache::~GaussNewtonCache() = default;

namespace {

// The linearizations' shared state in one GaussNewton run: the free variables' numbering, the
// sparse Hessian's slots and symbolic analysis (the run's own, or a cache's), and the saved
// poses of a trial step.
struct RunState {
  explicit RunState(const LocalProblem& p) : problem(p) {}
  const LocalProblem& problem;
  std::vector<int> free_index;
  int num_free = 0;
  std::vector<int>* slots = nullptr;
  SparseLLT* sparse_llt = nullptr;
  bool analyzed = false;
  std::vector<double> saved;
};

// With nothing free or no iteration asked for: only the chi2 (per factor, when asked).
void EvaluateWithoutSteps(const LocalProblem& problem, GaussNewtonResult* result,
                          std::vector<double>* factor_chi2) {
  if (factor_chi2 != nullptr) {
    factor_chi2->resize(problem.factors.size());
    for (size_t f = 0; f < problem.factors.size(); ++f) {
      (*factor_chi2)[f] = LocalFactorChi2(problem, static_cast<int>(f));
    }
  }
  result->initial_chi2 = result->final_chi2 = LocalChi2(problem);
}

// The cache's state (null without a cache). When it holds the structure of `structure_key`
// (`size` tangent variables, `factors` factors), *lin takes its Hessian pattern and *analyzed
// is set; else it is marked for rebuilding.
GaussNewtonCache::State* ReuseCache(GaussNewtonCache* cache, uint64_t structure_key, int size,
                                    size_t factors, Linearization* lin, bool* analyzed) {
  if (cache == nullptr) return nullptr;
  if (cache->state == nullptr) cache->state = std::make_unique<GaussNewtonCache::State>();
  GaussNewtonCache::State* state = cache->state.get();
  if (state->size == size && state->key == structure_key && state->factors == factors &&
      !state->slots.empty()) {
    lin->sparse_h = state->pattern;  // Linearize refills its values through the slots
    *analyzed = true;
  } else {
    state->size = -1;  // rebuilt below
    state->slots.clear();
  }
  return state;
}

// Gauss-Newton first; a step that fails or raises chi2 is undone and retried with Marquardt
// damping (lambda * diag(H), lambda 1e-4 then x10, up to kMaxRetries times), which lands on
// gradient-descent-like steps from a poor start (the top level after a 3D loop closure).
constexpr int kMaxRetries = 8;

// One iteration from `lin` (chi2 `chi2`): with a step accepted, the poses have moved, *next is
// the linearization there and *accepted is true; else the poses are back where they were.
// `*lambda` is the damping, carried from iteration to iteration. Fails when the undamped
// normal equations are singular.
Status Iterate(RunState* run, const Linearization& lin, double chi2, double* lambda,
               Linearization* next, bool* accepted) {
  const LocalProblem& problem = run->problem;
  const std::vector<int>& free_index = run->free_index;
  const int t = TangentSize(problem.kind);
  const int a = AmbientSize(problem.kind);
  std::vector<double>& saved = run->saved;
  *accepted = false;
  for (int attempt = 0; attempt <= kMaxRetries && !*accepted; ++attempt) {
    Linearization damped;
    const Linearization* system = &lin;
    if (*lambda > 0.0) {
      damped = lin;
      if (damped.dense) {
        damped.dense_h.diagonal() += *lambda * lin.dense_h.diagonal();
      } else {
        for (int i = 0; i < damped.size; ++i) damped.sparse_h.coeffRef(i, i) *= 1.0 + *lambda;
      }
      system = &damped;
    }
    Eigen::MatrixXd step;
    const Status solved =
        SolveNormal(*system, -lin.gradient, &step, run->sparse_llt, &run->analyzed);
    if (!solved.ok()) {
      if (*lambda == 0.0) return solved;  // singular: a free direction, not a bad start
      *lambda *= 10.0;
      continue;
    }
    for (size_t v = 0; v < problem.poses.size(); ++v) {
      if (free_index[v] < 0) continue;
      std::copy(problem.poses[v], problem.poses[v] + a, saved.begin() + v * a);
      ManifoldPlus(problem.kind, problem.poses[v], step.data() + free_index[v] * t);
    }
    const Status status = Linearize(problem, free_index, run->num_free, next, run->slots);
    if (status.ok() && next->chi2 <= chi2) {
      *accepted = true;
      *lambda = *lambda > 0.0 ? *lambda / 10.0 : 0.0;
      if (*lambda < 1e-6) *lambda = 0.0;
      break;
    }
    for (size_t v = 0; v < problem.poses.size(); ++v) {  // undo
      if (free_index[v] >= 0)
        std::copy(saved.begin() + v * a, saved.begin() + (v + 1) * a, problem.poses[v]);
    }
    *lambda = *lambda > 0.0 ? *lambda * 10.0 : 1e-4;
  }
  return Status::Ok();
}

// GaussNewton; *final_lin (if not null) receives the linearization at the final estimates, or
// size -1 when none was made (nothing free, or no iteration asked for).
Status RunGaussNewton(const LocalProblem& problem, int max_iterations, double relative_tolerance,
                      GaussNewtonResult* result, GaussNewtonCache* cache, uint64_t structure_key,
                      std::vector<double>* factor_chi2, Linearization* final_lin) {
  if (final_lin != nullptr) final_lin->size = -1;
  CHECK_EQ(problem.poses.size(), problem.held.size());
  RunState run(problem);
  run.num_free = NumberFree(problem, &run.free_index);
  const int t = TangentSize(problem.kind);
  const int a = AmbientSize(problem.kind);
  *result = GaussNewtonResult();
  if (run.num_free == 0 || max_iterations == 0) {
    EvaluateWithoutSteps(problem, result, factor_chi2);
    return Status::Ok();
  }
  // Sparse: the Hessian's pattern and symbolic analysis are built once per run, or once per
  // structure with a cache.
  std::vector<int> local_slots;
  SparseLLT local_llt;
  Linearization lin;
  lin.per_factor = factor_chi2 != nullptr;
  GaussNewtonCache::State* state = ReuseCache(cache, structure_key, run.num_free * t,
                                              problem.factors.size(), &lin, &run.analyzed);
  run.slots = state != nullptr ? &state->slots : &local_slots;
  run.sparse_llt = state != nullptr ? &state->llt : &local_llt;
  CAIRN_RETURN_IF_ERROR(Linearize(problem, run.free_index, run.num_free, &lin, run.slots));
  if (state != nullptr && state->size < 0 && !lin.dense) {
    state->key = structure_key;
    state->size = run.num_free * t;
    state->factors = problem.factors.size();
    state->pattern = lin.sparse_h;
  }
  result->initial_chi2 = lin.chi2;
  double chi2 = lin.chi2;
  Linearization next = lin;  // same pattern; the two swap on every accepted step
  run.saved.resize(problem.poses.size() * a);
  double lambda = 0.0;
  for (int iteration = 0; iteration < max_iterations; ++iteration) {
    bool accepted = false;
    CAIRN_RETURN_IF_ERROR(Iterate(&run, lin, chi2, &lambda, &next, &accepted));
    if (!accepted) break;
    ++result->iterations;
    const double decrease = chi2 - next.chi2;
    chi2 = next.chi2;
    std::swap(lin, next);
    if (decrease <= relative_tolerance * std::max(chi2, 1e-300)) break;
  }
  result->final_chi2 = chi2;
  if (factor_chi2 != nullptr) *factor_chi2 = lin.factor_chi2;  // lin: the accepted estimates
  if (final_lin != nullptr) *final_lin = std::move(lin);
  return Status::Ok();
}

// The marginal covariance block of `variable` (free, numbered by free_index) from `lin`.
Status MarginalFromLinearization(const Linearization& lin, const std::vector<int>& free_index,
                                 int variable, int t, SparseLLT* sparse_llt, bool* analyzed,
                                 Eigen::MatrixXd* covariance) {
  Eigen::MatrixXd rhs = Eigen::MatrixXd::Zero(lin.size, t);
  rhs.middleRows(free_index[variable] * t, t).setIdentity();
  Eigen::MatrixXd x;
  CAIRN_RETURN_IF_ERROR(SolveNormal(lin, rhs, &x, sparse_llt, analyzed));
  const Eigen::MatrixXd block = x.middleRows(free_index[variable] * t, t);
  *covariance = 0.5 * (block + block.transpose());
  return Status::Ok();
}

}  // namespace

Status GaussNewton(const LocalProblem& problem, int max_iterations, double relative_tolerance,
                   GaussNewtonResult* result, GaussNewtonCache* cache, uint64_t structure_key,
                   std::vector<double>* factor_chi2) {
  return RunGaussNewton(problem, max_iterations, relative_tolerance, result, cache, structure_key,
                        factor_chi2, nullptr);
}

Status GaussNewtonWithMarginal(const LocalProblem& problem, int max_iterations,
                               double relative_tolerance, int variable, GaussNewtonResult* result,
                               Eigen::MatrixXd* covariance) {
  CHECK(!problem.held[variable]);
  GaussNewtonCache cache;  // the run's sparse analysis, reused for the marginal
  Linearization lin;
  CAIRN_RETURN_IF_ERROR(RunGaussNewton(problem, max_iterations, relative_tolerance, result, &cache,
                                       0, nullptr, &lin));
  if (lin.size < 0) return LocalMarginalCovariance(problem, variable, covariance);
  std::vector<int> free_index;
  NumberFree(problem, &free_index);
  const bool sparse_analyzed =
      !lin.dense && cache.state != nullptr && cache.state->size == lin.size;
  bool analyzed = sparse_analyzed;
  return MarginalFromLinearization(lin, free_index, variable, TangentSize(problem.kind),
                                   sparse_analyzed ? &cache.state->llt : nullptr,
                                   sparse_analyzed ? &analyzed : nullptr, covariance);
}

Status LocalMarginalCovariance(const LocalProblem& problem, int variable,
                               Eigen::MatrixXd* covariance) {
  CHECK(!problem.held[variable]);
  std::vector<int> free_index;
  const int num_free = NumberFree(problem, &free_index);
  const int t = TangentSize(problem.kind);
  Linearization lin;
  CAIRN_RETURN_IF_ERROR(Linearize(problem, free_index, num_free, &lin));
  return MarginalFromLinearization(lin, free_index, variable, t, nullptr, nullptr, covariance);
}

Status TangentJacobian(VertexKind kind, const ceres::CostFunction& cost,
                       const std::vector<const double*>& poses, int block,
                       Eigen::MatrixXd* jacobian, Eigen::VectorXd* residual) {
  const int r = cost.num_residuals();
  RowMajor ambient(r, AmbientSize(kind));
  std::vector<double*> jacobians(poses.size(), nullptr);
  jacobians[block] = ambient.data();
  residual->resize(r);
  if (!cost.Evaluate(poses.data(), residual->data(), jacobians.data())) {
    return Status::Internal("a cost function failed to evaluate");
  }
  RowMajor plus;
  PlusJacobian(kind, poses[block], &plus);
  *jacobian = ambient * plus;
  return Status::Ok();
}

}  // namespace internal
}  // namespace cairn
