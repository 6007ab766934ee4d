// The hierarchy's local Gauss-Newton solver (hierarchy/src/local_solver.h): a run reusing its
// sparse structure through GaussNewtonCache, and GaussNewtonWithMarginal's covariance from the
// run's final linearization, give the same numbers as the plain calls; per-factor chi2 sums to
// the run's chi2.
#include "local_solver.h"

#include <array>
#include <memory>
#include <random>
#include <vector>

#include "hierarchy/hierarchy_test_util.h"

namespace cairn::testing {
namespace {

using internal::GaussNewtonResult;
using internal::LocalProblem;

// A simulated graph as a local problem (its own pose copies and costs), first vertex held.
struct Problem {
  std::vector<std::array<double, kMaxVertexAmbientSize>> poses;
  std::vector<std::unique_ptr<ceres::CostFunction>> costs;
  LocalProblem problem;

  Problem(const PoseGraph& graph, VertexKind kind) {
    problem.kind = kind;
    for (const Vertex& v : graph.vertices()) poses.push_back(v.estimate);
    for (auto& p : poses) problem.poses.push_back(p.data());
    problem.held.assign(poses.size(), 0);
    problem.held[0] = 1;
    for (const Factor& f : graph.factors()) {
      costs.push_back(graph.registry().Find(f.tag)->make_cost(f));
      internal::LocalFactor local;
      local.cost = costs.back().get();
      for (VertexId id : f.vertices) local.variables.push_back(graph.VertexIndex(id));
      problem.factors.push_back(local);
    }
  }
};

// Perturbs every free pose's translation (same seed: same perturbation).
void Perturb(Problem* p, uint32_t seed) {
  std::mt19937 rng(seed);
  for (size_t i = 1; i < p->poses.size(); ++i) {
    for (int k = 0; k < 2; ++k) p->poses[i][k] += Uniform(&rng, -0.2, 0.2);
  }
}

TEST(LocalSolver, CachedSparseStructureGivesTheSameRuns) {
  const PoseGraph graph = SimulatedGraph2(World::kManhattan, 120);  // 357 variables: sparse
  Problem cached(graph, VertexKind::kSE2), plain(graph, VertexKind::kSE2);
  internal::GaussNewtonCache cache;
  for (int run = 0; run < 3; ++run) {
    Perturb(&cached, 7 + run);
    Perturb(&plain, 7 + run);
    GaussNewtonResult a, b;
    std::vector<double> factor_chi2;
    ASSERT_TRUE(internal::GaussNewton(cached.problem, 3, 1e-12, &a, &cache, /*structure_key=*/42,
                                      &factor_chi2)
                    .ok());
    ASSERT_TRUE(internal::GaussNewton(plain.problem, 3, 1e-12, &b).ok());
    EXPECT_EQ(a.iterations, b.iterations);
    EXPECT_NEAR(a.final_chi2, b.final_chi2, 1e-12 * b.final_chi2);
    for (size_t i = 0; i < cached.poses.size(); ++i) {
      for (int k = 0; k < 3; ++k) EXPECT_NEAR(cached.poses[i][k], plain.poses[i][k], 1e-10);
    }
    ASSERT_EQ(factor_chi2.size(), cached.problem.factors.size());
    double sum = 0.0;
    for (double c : factor_chi2) sum += c;
    EXPECT_NEAR(sum, a.final_chi2, 1e-9 * a.final_chi2);
    EXPECT_NEAR(internal::LocalChi2(cached.problem), a.final_chi2, 1e-9 * a.final_chi2);
  }
  // Another structure under another key: the cache rebuilds (holding a second vertex changes
  // the free variables).
  cached.problem.held[1] = 1;
  plain.problem.held[1] = 1;
  Perturb(&cached, 99);
  Perturb(&plain, 99);
  GaussNewtonResult a, b;
  ASSERT_TRUE(
      internal::GaussNewton(cached.problem, 3, 1e-12, &a, &cache, /*structure_key=*/43).ok());
  ASSERT_TRUE(internal::GaussNewton(plain.problem, 3, 1e-12, &b).ok());
  EXPECT_NEAR(a.final_chi2, b.final_chi2, 1e-12 * b.final_chi2);
}

TEST(LocalSolver, MarginalFromTheFinalLinearizationEqualsANewOne) {
  for (int poses : {12, 80}) {  // dense and sparse normal equations
    SCOPED_TRACE(poses);
    const PoseGraph graph = SimulatedGraph2(World::kManhattan, poses);
    Problem fused(graph, VertexKind::kSE2), separate(graph, VertexKind::kSE2);
    Perturb(&fused, 3);
    Perturb(&separate, 3);
    const int variable = poses - 1;
    GaussNewtonResult a, b;
    Eigen::MatrixXd fused_covariance, separate_covariance;
    ASSERT_TRUE(
        internal::GaussNewtonWithMarginal(fused.problem, 5, 1e-12, variable, &a, &fused_covariance)
            .ok());
    ASSERT_TRUE(internal::GaussNewton(separate.problem, 5, 1e-12, &b).ok());
    ASSERT_TRUE(
        internal::LocalMarginalCovariance(separate.problem, variable, &separate_covariance).ok());
    EXPECT_EQ(a.iterations, b.iterations);
    ASSERT_EQ(fused_covariance.rows(), 3);
    EXPECT_LT((fused_covariance - separate_covariance).cwiseAbs().maxCoeff(),
              1e-12 * separate_covariance.cwiseAbs().maxCoeff());
    EXPECT_GT(fused_covariance.determinant(), 0.0);
  }
}

}  // namespace
}  // namespace cairn::testing
