// GNC (graduated_non_convexity.h) on simulated graphs with planted wrong loop closures, against
// the optimum without them; the chi-square quantile it takes its thresholds from.
#include "cairn/solvers/graduated_non_convexity.h"

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "builtin_test_util.h"
#include "cairn/solvers/chi_square.h"
#include "cairn/toolkit/simulation.h"
#include "gtest/gtest.h"
#include "robust_solver_test_util.h"
#include "simulation_test_util.h"
#include "test_util.h"

namespace cairn {
namespace {

using testing::Planted;
using testing::PlantedGraph;
using testing::PositionRms;

// Published values (e.g. NIST's table of the chi-square distribution's upper critical values).
TEST(ChiSquareTest, QuantilesMatchTheTables) {
  const struct {
    int dof;
    double probability;
    double quantile;
  } table[] = {{1, 0.95, 3.841459},  {2, 0.99, 9.210340}, {3, 0.99, 11.344867},
               {6, 0.99, 16.811894}, {6, 0.5, 5.348121},  {10, 0.999, 29.588298}};
  for (const auto& row : table) {
    SCOPED_TRACE(row.dof);
    EXPECT_NEAR(ChiSquareQuantile(row.dof, row.probability), row.quantile, 1e-5);
    EXPECT_NEAR(ChiSquareCdf(row.dof, row.quantile), row.probability, 1e-7);
  }
  EXPECT_EQ(ChiSquareCdf(3, 0.0), 0.0);
  EXPECT_NEAR(ChiSquareCdf(2, 4.0), 1.0 - std::exp(-2.0), 1e-14);  // 2 dof: 1 - e^(-x/2)
  EXPECT_TRUE(std::isnan(ChiSquareQuantile(0, 0.5)));
  EXPECT_TRUE(std::isnan(ChiSquareQuantile(3, 1.0)));
}

// The tail's quantile where 1 - tail is not representable: 3 dof has the closed form
// P(X > x) = erfc(sqrt(x / 2)) + sqrt(2x / pi) exp(-x / 2), 2 dof exp(-x / 2).
TEST(ChiSquareTest, TailQuantilesHoldForTinyTails) {
  for (const double tail : {1e-4, 1e-9, 1e-14, 1e-20, 1e-100}) {
    SCOPED_TRACE(tail);
    const double x3 = ChiSquareTailQuantile(3, tail);
    const double closed =
        std::erfc(std::sqrt(x3 / 2.0)) + std::sqrt(2.0 * x3 / M_PI) * std::exp(-x3 / 2.0);
    EXPECT_NEAR(closed / tail, 1.0, 1e-8);
    EXPECT_NEAR(ChiSquareTail(3, x3) / tail, 1.0, 1e-8);
    EXPECT_NEAR(ChiSquareTailQuantile(2, tail), -2.0 * std::log(tail), 1e-8 * -std::log(tail));
  }
  // Reference values (6 dof: P(X > x) = exp(-x/2) (1 + x/2 + x^2/8)).
  EXPECT_NEAR(ChiSquareTailQuantile(3, 1e-9), 44.84127533056, 1e-8);
  EXPECT_NEAR(ChiSquareTailQuantile(6, 1e-20), 106.6995481420, 1e-8);
  // A small lower-tail probability keeps its precision (1 - p would round it away).
  EXPECT_NEAR(ChiSquareCdf(3, ChiSquareQuantile(3, 1e-10)) / 1e-10, 1.0, 1e-8);
  EXPECT_GT(ChiSquareQuantile(3, 1e-17), 0.0);
  EXPECT_EQ(ChiSquareTail(3, 0.0), 1.0);
  EXPECT_EQ(ChiSquareTail(3, INFINITY), 0.0);
  EXPECT_TRUE(std::isnan(ChiSquareTail(0, 1.0)));
  EXPECT_TRUE(std::isnan(ChiSquareTail(3, NAN)));
  EXPECT_TRUE(std::isnan(ChiSquareTailQuantile(3, 0.0)));
  EXPECT_TRUE(std::isnan(ChiSquareTailQuantile(0, 0.5)));
  EXPECT_TRUE(std::isnan(ChiSquareQuantile(3, 0.0)));
  EXPECT_TRUE(std::isnan(ChiSquareQuantile(3, NAN)));
}

// Both losses reject every planted outlier (half the loop closures wrong on the plane, a third
// in 3D) and end within the 5 cm of the optimum without the outliers. TLS keeps at
// least 95% of the true closures (at p = 0.99 a true one may lie beyond its threshold);
// Geman-McClure, whose weights stay fractional, at least 85% (measured: 90% and 86%).
TEST(GncTest, RejectsThePlantedOutliersAndReachesTheCleanOptimum) {
  for (World world : {World::kManhattan, World::kSphere}) {
    for (GncOptions::Loss loss :
         {GncOptions::Loss::kTruncatedLeastSquares, GncOptions::Loss::kGemanMcClure}) {
      SCOPED_TRACE(std::string(WorldName(world)) + " " + GncLossName(loss));
      Planted planted = PlantedGraph(world, 200, world == World::kSphere ? 0.3 : 0.5, 3);
      ASSERT_FALSE(planted.outliers.empty());
      PoseGraph clean = planted.without;
      OptimizerSummary clean_summary;
      ASSERT_TRUE(Optimize(&clean, OptimizerOptions(), &clean_summary).ok());

      GncOptions options;
      options.loss = loss;
      GncSummary summary;
      ASSERT_TRUE(OptimizeGnc(&planted.graph, options, &summary).ok());
      EXPECT_TRUE(summary.converged) << summary.termination;
      EXPECT_GT(summary.steps, 0);
      ASSERT_EQ(summary.weights.size(), planted.graph.factors().size());
      size_t rejected_outliers = 0;
      for (size_t f : summary.rejected) {
        const bool outlier = std::count(planted.outliers.begin(), planted.outliers.end(), f) > 0;
        rejected_outliers += outlier;
        if (loss == GncOptions::Loss::kTruncatedLeastSquares) {
          EXPECT_EQ(summary.weights[f], 0.0) << f;  // TLS ends with binary weights
        }
      }
      EXPECT_EQ(rejected_outliers, planted.outliers.size());
      const size_t true_closures =
          summary.kept.size() + summary.rejected.size() - planted.outliers.size();
      EXPECT_GE(summary.kept.size(), 0.95 * true_closures);
      // Kept from the loss's weight at its threshold: TLS 1/2, Geman-McClure at mu = 1 1/4.
      const double kept_weight = loss == GncOptions::Loss::kTruncatedLeastSquares ? 0.5 : 0.25;
      for (size_t f : summary.kept) EXPECT_GE(summary.weights[f], kept_weight) << f;
      for (size_t f : summary.rejected) EXPECT_LT(summary.weights[f], kept_weight) << f;
      EXPECT_LT(PositionRms(planted.graph, clean), 0.05);

      // kept_chi2 is the chi2 of the trusted and kept factors at the result.
      PoseGraph kept(&testing::BuiltinRegistry());
      for (const Vertex& vertex : planted.graph.vertices())
        ASSERT_TRUE(kept.AddVertex(vertex).ok());
      for (size_t f = 0; f < planted.graph.factors().size(); ++f) {
        if (std::count(summary.rejected.begin(), summary.rejected.end(), f) == 0) {
          ASSERT_TRUE(kept.AddFactor(planted.graph.factors()[f]).ok());
        }
      }
      double kept_chi2 = 0.0;
      ASSERT_TRUE(ComputeChi2(kept, &kept_chi2).ok());
      EXPECT_NEAR(summary.kept_chi2, kept_chi2, 1e-9 * kept_chi2);
    }
  }
}

// Without outliers nothing is rejected and the result is the plain optimum.
TEST(GncTest, KeepsEveryClosureWithoutOutliers) {
  testing::ExpectKeepsEveryClosureWithoutOutliers(&OptimizeGnc);
}

TEST(GncTest, RefusesBadOptionsAndEmptyGraphsWithoutTouchingTheGraph) {
  testing::ExpectRefusesBadOptionsAndEmptyGraphs<GncOptions, GncSummary>(
      &OptimizeGnc, {
                        {"probability 1", [](GncOptions* o) { o->inlier_probability = 1.0; }},
                        {"mu factor 1", [](GncOptions* o) { o->mu_factor = 1.0; }},
                        {"negative steps", [](GncOptions* o) { o->max_steps = -1; }},
                        {"weight tolerance 0.5", [](GncOptions* o) { o->weight_tolerance = 0.5; }},
                        {"no iterations", [](GncOptions* o) { o->iterations_per_step = 0; }},
                    });
  GncOptions::Loss loss;
  EXPECT_FALSE(ParseGncLoss("huber", &loss).ok());
  ASSERT_TRUE(ParseGncLoss("gm", &loss).ok());
  EXPECT_EQ(loss, GncOptions::Loss::kGemanMcClure);
}

}  // namespace
}  // namespace cairn
