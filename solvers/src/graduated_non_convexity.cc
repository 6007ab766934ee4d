#include "cairn/solvers/graduated_non_convexity.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <memory>

#include "cairn/core/enum_names.h"
#include "cairn/core/spanning_tree.h"
#include "cairn/solvers/chi_square.h"
#include "cairn/solvers/fill_reducing_ordering.h"
#include "cairn/solvers/graph_problem.h"
#include "levenberg_marquardt.h"
#include "solve_start.h"

namespace cairn {
namespace {

using Loss = GncOptions::Loss;

// The losses on a loop closure's normalized residual s = chi2 / c^2 (threshold 1): the weight of
// the surrogate at mu, mu's first value from the largest s, and its next value.
double Weight(Loss loss, double mu, double s) {
  if (loss == Loss::kGemanMcClure) {
    const double ratio = mu / (s + mu);
    return ratio * ratio;
  }
  if (s <= mu / (mu + 1.0)) return 1.0;
  if (s >= (mu + 1.0) / mu) return 0.0;
  return std::sqrt(mu * (mu + 1.0) / s) - mu;
}

// The weight from which a closure counts as kept: the loss's weight at the threshold (s = 1) at
// the schedule's end (TLS: 1/2 as mu grows; Geman-McClure at mu = 1: 1/4).
double KeptWeight(Loss loss) { return loss == Loss::kGemanMcClure ? 0.25 : 0.5; }

double InitialMu(Loss loss, double max_s) {
  return loss == Loss::kGemanMcClure ? 2.0 * max_s : 1.0 / (2.0 * max_s - 1.0);
}

// The poses composed along the trusted factors only (odometry, priors): a spanning tree that
// no loop closure enters. Vertices it does not reach keep their estimates.
Status ComposeAlongTrustedFactors(const std::vector<bool>& closure, PoseGraph* graph) {
  if (std::find(closure.begin(), closure.end(), false) == closure.end()) return Status::Ok();
  PoseGraph trusted(&graph->registry());
  for (const Vertex& vertex : graph->vertices()) CAIRN_RETURN_IF_ERROR(trusted.AddVertex(vertex));
  for (size_t f = 0; f < graph->factors().size(); ++f) {
    if (!closure[f]) CAIRN_RETURN_IF_ERROR(trusted.AddFactor(graph->factors()[f]));
  }
  CAIRN_RETURN_IF_ERROR(InitializeFromSpanningTree(&trusted));
  for (const Vertex& vertex : trusted.vertices())
    CAIRN_RETURN_IF_ERROR(graph->SetEstimate(vertex.id, vertex.estimate.data()));
  return Status::Ok();
}

// `structure` without the residuals (factors) of weight 0: they add nothing to J^T J or J^T r,
// and a wrong loop closure between far-apart poses costs fill-in in the factorization.
internal::FreeBlockStructure WithoutZeroWeights(const internal::FreeBlockStructure& structure,
                                                const std::vector<double>& weights) {
  internal::FreeBlockStructure kept = structure;
  kept.residuals.clear();
  kept.residual_blocks.clear();
  kept.adjacency.assign(structure.pointers.size(), {});
  for (size_t r = 0; r < structure.residuals.size(); ++r) {
    if (weights[r] == 0.0) continue;
    kept.residuals.push_back(structure.residuals[r]);
    kept.residual_blocks.push_back(structure.residual_blocks[r]);
    for (int a : structure.residual_blocks[r]) {
      for (int b : structure.residual_blocks[r]) {
        if (a >= 0 && b >= 0 && a != b) kept.adjacency[a].push_back(b);
      }
    }
  }
  return kept;
}

}  // namespace

constexpr internal::EnumName<Loss> kGncLossNames[] = {{Loss::kTruncatedLeastSquares, "tls"},
                                                      {Loss::kGemanMcClure, "gm"}};

CAIRN_ENUM_NAME_FUNCTIONS(GncOptions::Loss, kGncLossNames, "GNC loss", ParseGncLoss, GncLossName)

Status GncOptions::Validate() const {
  if (!(inlier_probability > 0.0 && inlier_probability < 1.0))
    return Status::InvalidArgument("GNC: inlier_probability must be in (0, 1)");
  if (!(mu_factor > 1.0)) return Status::InvalidArgument("GNC: mu_factor must be above 1");
  if (max_steps < 0) return Status::InvalidArgument("GNC: max_steps must be >= 0");
  if (!(weight_tolerance > 0.0 && weight_tolerance < 0.5))
    return Status::InvalidArgument("GNC: weight_tolerance must be in (0, 0.5)");
  if (iterations_per_step < 1)
    return Status::InvalidArgument("GNC: iterations_per_step must be >= 1");
  return Status::Ok();
}

Status OptimizeGnc(PoseGraph* graph, const GncOptions& options, GncSummary* summary) {
  const auto start = std::chrono::steady_clock::now();
  CAIRN_RETURN_IF_ERROR(internal::StartSolve(*graph, options, summary));
  const std::vector<Factor>& factors = graph->factors();

  const size_t m = factors.size();
  std::vector<bool> closure(m, false);
  std::vector<double> threshold(m, 1.0);  // c^2
  for (size_t f = 0; f < m; ++f) {
    closure[f] = IsBinaryFactor(factors[f]) && ClassifyEdge(factors[f]) == EdgeKind::kLoopClosure;
    const FactorType* type = graph->registry().Find(factors[f].tag);
    threshold[f] = ChiSquareQuantile(type->error_size, options.inlier_probability);
  }

  PoseGraph work = *graph;
  if (options.start == GncOptions::Start::kOdometry)
    CAIRN_RETURN_IF_ERROR(ComposeAlongTrustedFactors(closure, &work));

  std::vector<double> weights(m, 1.0);  // read by the problem's costs at every evaluation
  internal::GraphProblem problem(work);
  OptimizerSummary inner;
  CAIRN_RETURN_IF_ERROR(problem.Build(/*robust=*/false, &inner, weights.data()));
  summary->components = inner.components;
  internal::FreeBlockStructure structure = problem.ComputeFreeBlockStructure();
  std::vector<double> chi2;
  CAIRN_RETURN_IF_ERROR(problem.FactorChi2s(&chi2));
  for (double c : chi2) summary->initial_chi2 += c;

  if (!structure.pointers.empty()) {
    double scalars = 0.0;
    for (int size : structure.tangent_sizes) scalars += size;
    const double block_size = scalars / structure.tangent_sizes.size();
    // The minimizer's pattern holds the factors of nonzero weight (TLS zeroes the outliers).
    // GraphProblem adds one residual per factor, in factor order: residual f is factor f.
    if (structure.residuals.size() != m)
      return Status::Internal("GNC: the problem's residuals are not the graph's factors");
    std::unique_ptr<internal::LevenbergMarquardt> minimizer;
    std::vector<bool> in_pattern(m, true);  // the factors the minimizer's pattern holds
    size_t held = m;
    const auto analyze = [&]() -> Status {
      held = 0;
      for (size_t f = 0; f < m; ++f) {
        in_pattern[f] = weights[f] != 0.0;
        held += in_pattern[f];
      }
      const internal::FreeBlockStructure kept = WithoutZeroWeights(structure, weights);
      internal::EliminationOrder order;
      CAIRN_RETURN_IF_ERROR(internal::ChooseEliminationOrder(kept.adjacency, block_size, &order));
      minimizer = std::make_unique<internal::LevenbergMarquardt>();
      return minimizer->Setup(kept, order.order, &problem);
    };
    CAIRN_RETURN_IF_ERROR(analyze());
    // Analyzed anew when a factor outside the pattern has a weight again (it must be solved
    // with) or when a tenth of the factors the pattern holds have weight 0.
    const auto needs_analysis = [&]() {
      size_t zero_held = 0;
      for (size_t f = 0; f < m; ++f) {
        if (!in_pattern[f] && weights[f] != 0.0) return true;
        zero_held += in_pattern[f] && weights[f] == 0.0;
      }
      return 10 * zero_held > held;
    };
    OptimizerOptions solve_options = OptimizerOptions::FromEstimates();
    const auto solve = [&](int max_iterations) -> Status {
      if (needs_analysis()) CAIRN_RETURN_IF_ERROR(analyze());
      solve_options.max_iterations = max_iterations;
      OptimizerSummary run;
      CAIRN_RETURN_IF_ERROR(minimizer->Run(solve_options, &run));
      summary->iterations += run.iterations;
      return problem.FactorChi2s(&chi2);
    };
    // 1. The unweighted solve; 2. the surrogate from convex towards the loss, one weighted
    // solve per mu.
    CAIRN_RETURN_IF_ERROR(solve(OptimizerOptions().max_iterations));
    double max_s = 0.0;
    for (size_t f = 0; f < m; ++f) {
      if (closure[f]) max_s = std::max(max_s, chi2[f] / threshold[f]);
    }
    const bool all_inliers =
        options.loss == Loss::kTruncatedLeastSquares ? 2.0 * max_s <= 1.0 : max_s <= 0.5;
    double mu = all_inliers ? 0.0 : InitialMu(options.loss, max_s);
    summary->converged = all_inliers;
    while (!summary->converged && summary->steps < options.max_steps) {
      bool binary = true;
      for (size_t f = 0; f < m; ++f) {
        if (!closure[f]) continue;
        weights[f] = Weight(options.loss, mu, chi2[f] / threshold[f]);
        binary = binary && (weights[f] < options.weight_tolerance ||
                            weights[f] > 1.0 - options.weight_tolerance);
      }
      CAIRN_RETURN_IF_ERROR(solve(options.iterations_per_step));
      ++summary->steps;
      summary->final_mu = mu;
      if (options.loss == Loss::kTruncatedLeastSquares) {
        summary->converged = binary;
        mu *= options.mu_factor;
      } else {
        summary->converged = mu <= 1.0;
        mu = std::max(1.0, mu / options.mu_factor);
      }
    }
  } else {
    summary->converged = true;
  }
  summary->termination = summary->converged ? "CONVERGENCE" : "NO_CONVERGENCE";

  problem.WriteBack(&work);
  const bool any_kept = std::any_of(weights.begin(), weights.end(),
                                    [&](double w) { return w >= KeptWeight(options.loss); });
  if (options.refine_kept && any_kept) {
    // The kept factors alone, solved again from their guess (Optimize's kAuto: the chordal one
    // unless GNC's estimate has the lower chi2): GNC's path runs through the outliers' pull and
    // can end in a local minimum of the inliers' problem that a global guess avoids.
    PoseGraph kept(&work.registry());
    for (const Vertex& vertex : work.vertices()) CAIRN_RETURN_IF_ERROR(kept.AddVertex(vertex));
    for (size_t f = 0; f < m; ++f) {
      if (weights[f] >= KeptWeight(options.loss)) CAIRN_RETURN_IF_ERROR(kept.AddFactor(factors[f]));
    }
    OptimizerSummary refined;
    CAIRN_RETURN_IF_ERROR(Optimize(&kept, OptimizerOptions(), &refined));
    summary->iterations += refined.iterations;
    for (const Vertex& vertex : kept.vertices())
      CAIRN_RETURN_IF_ERROR(work.SetEstimate(vertex.id, vertex.estimate.data()));
    CAIRN_RETURN_IF_ERROR(ComputeFactorChi2s(work, &chi2));
  }
  for (const Vertex& vertex : work.vertices())
    CAIRN_RETURN_IF_ERROR(graph->SetEstimate(vertex.id, vertex.estimate.data()));
  summary->weights = weights;
  for (size_t f = 0; f < m; ++f) {
    summary->final_chi2 += chi2[f];
    const bool keep = weights[f] >= KeptWeight(options.loss);
    if (closure[f]) (keep ? summary->kept : summary->rejected).push_back(f);
    if (keep) summary->kept_chi2 += chi2[f];
  }
  summary->solve_seconds = summary->total_seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return Status::Ok();
}

}  // namespace cairn
