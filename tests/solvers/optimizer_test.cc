// Optimize / ComputeChi2: chi2 of a hand-made graph against a hand computation, gauge per
// component (lowest id or FIX; none with absolute priors), option validation and names,
// preconditions and failures. Convergence on simulated graphs is in
// optimizer_convergence_test.cc, the initial guesses in initial_guess_test.cc.
#include "cairn/solvers/optimizer.h"

#include <cmath>
#include <limits>
#include <map>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include <ceres/autodiff_cost_function.h>

#include "cairn/core/graph_io.h"
#include "cairn/core/information.h"
#include "cairn/solvers/chordal_initialization.h"
#include "cairn/toolkit/simulation.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "simulation_test_util.h"

namespace cairn {
namespace {

using testing::BuiltinRegistry;
using ::testing::ElementsAre;
using ::testing::HasSubstr;

// Four SE2 and three SE3 vertices, non-diagonal information everywhere, an SE2 angle
// difference across +-pi (vertices 2 and 3), SE3 quaternions with w < 0 and not unit norm.
constexpr char kHandMadeGraph[] = R"(# hand-made mixed graph
VERTEX_SE2 0 0 0 0
VERTEX_SE2 1 1.1 0.05 0.12
VERTEX_SE2 2 2.05 0.3 3.1
VERTEX_SE2 3 1.0 1.2 -3.05
EDGE_SE2 0 1 1 0 0.1 100 10 5 80 -3 400
EDGE_SE2 1 2 1 0.2 2.9 50 -2 1 60 4 300
EDGE_SE2 2 3 -1 0.9 0.1 70 3 -2 90 1 200
EDGE_SE2 0 3 1.0 1.3 -3.0 40 1 1 40 1 100
VERTEX_SE3:QUAT 10 0 0 0 0 0 0 1
VERTEX_SE3:QUAT 11 1 0.1 -0.1 0.05 0.02 0.1 0.99
VERTEX_SE3:QUAT 12 1.9 1.1 0.2 -0.1 0.3 0.2 -0.9
EDGE_SE3:QUAT 10 11 1 0 0 0 0 0.1 1 100 1 0 0.5 0 0 110 2 0 0.5 0 120 0 0 1 400 3 0 410 4 420
EDGE_SE3:QUAT 11 12 1 1 0 0.1 -0.3 -0.2 0.9 200 -5 3 1 0 2 150 0 -4 2 1 180 1 0 -3 500 10 -5 450 8 600
EDGE_SE3:QUAT 10 12 2 1 0 0 0.3 0.2 -1 100 1 0 0.5 0 0 110 2 0 0.5 0 120 0 0 1 400 3 0 410 4 420
)";

// chi2 of g2o text computed here from the text alone: its own tokenizer, Eigen isometries.
double HandChi2(const std::string& text) {
  std::map<long, std::vector<double>> vertices;
  double chi2 = 0.0;
  std::istringstream lines(text);
  std::string line;
  while (std::getline(lines, line)) {
    std::istringstream in(line);
    std::string tag;
    if (!(in >> tag) || tag[0] == '#') continue;
    const bool se2 = tag == "VERTEX_SE2" || tag == "EDGE_SE2";
    const int pose_size = se2 ? 3 : 7, error_size = se2 ? 3 : 6;
    if (tag.rfind("VERTEX", 0) == 0) {
      long id;
      in >> id;
      std::vector<double> x(pose_size);
      for (double& v : x) in >> v;
      vertices[id] = x;
      continue;
    }
    long a, b;
    in >> a >> b;
    std::vector<double> z(pose_size);
    for (double& v : z) in >> v;
    Eigen::MatrixXd omega(error_size, error_size);
    for (int i = 0; i < error_size; ++i) {
      for (int j = i; j < error_size; ++j) {
        in >> omega(i, j);
        omega(j, i) = omega(i, j);
      }
    }
    EXPECT_TRUE(static_cast<bool>(in)) << line;
    Eigen::VectorXd e = se2 ? Eigen::VectorXd(testing::G2oErrorSE2(vertices[a].data(),
                                                                   vertices[b].data(), z.data()))
                            : Eigen::VectorXd(testing::G2oErrorSE3(vertices[a].data(),
                                                                   vertices[b].data(), z.data()));
    chi2 += e.dot(omega * e);
  }
  return chi2;
}

TEST(ComputeChi2Test, MatchesAHandComputationOnAMixedGraph) {
  PoseGraph graph(&BuiltinRegistry());
  ASSERT_TRUE(testing::ReadsInto(kHandMadeGraph, &graph));
  const double expected = HandChi2(kHandMadeGraph);
  ASSERT_GT(expected, 1.0);
  double chi2 = 0.0;
  ASSERT_TRUE(ComputeChi2(graph, &chi2).ok());
  EXPECT_NEAR(chi2, expected, 1e-9 * expected);
  EXPECT_NEAR(testing::IndependentChi2(graph), expected, 1e-9 * expected);
  // The SE2 pair 2-3 really is an angle difference across +-pi.
  EXPECT_GT(std::abs(graph.FindVertex(3)->estimate[2] - graph.FindVertex(2)->estimate[2]), M_PI);

  // Optimize reports the same initial chi2, and its final chi2 is ComputeChi2 of the result.
  PoseGraph optimized = graph;
  OptimizerSummary summary;
  ASSERT_TRUE(Optimize(&optimized, OptimizerOptions(), &summary).ok());
  EXPECT_NEAR(summary.initial_chi2, expected, 1e-9 * expected);
  double final_chi2 = 0.0;
  ASSERT_TRUE(ComputeChi2(optimized, &final_chi2).ok());
  EXPECT_NEAR(summary.final_chi2, final_chi2, 1e-9 * expected);
  EXPECT_NEAR(testing::IndependentChi2(optimized), final_chi2, 1e-9 * expected);
  EXPECT_LT(summary.final_chi2, summary.initial_chi2);
  EXPECT_EQ(summary.vertices, 7);
  EXPECT_EQ(summary.factors, 7);
  EXPECT_EQ(summary.components, 2);
  EXPECT_THAT(summary.constant_vertices, ElementsAre(0, 10));
}

// ---------------------------------------------------------------------------------------------
// Gauge.

constexpr char kTwoComponents[] = R"(VERTEX_SE2 0 0 0 0
VERTEX_SE2 1 1.2 0.1 0.05
VERTEX_SE2 2 2.1 -0.2 0.1
VERTEX_SE2 5 10 10 1
VERTEX_SE2 6 11 10.5 1.2
VERTEX_SE2 7 12 11 1.1
FIX 6
EDGE_SE2 0 1 1 0 0 100 0 0 100 0 400
EDGE_SE2 1 2 1 0 0 100 0 0 100 0 400
EDGE_SE2 0 2 2 0.1 0 100 0 0 100 0 400
EDGE_SE2 5 6 1 0 0.1 100 0 0 100 0 400
EDGE_SE2 6 7 1 0 0 100 0 0 100 0 400
EDGE_SE2 5 7 2 0 0.05 100 0 0 100 0 400
)";

bool SameEstimate(const Vertex& a, const Vertex& b) {
  for (int k = 0; k < BuiltinRegistry().FindVariable(a.tag)->ambient_size; ++k) {
    if (a.estimate[k] != b.estimate[k]) return false;
  }
  return true;
}

TEST(OptimizerGaugeTest, OneConstantVertexPerComponentLowestIdOrFix) {
  PoseGraph graph(&BuiltinRegistry());
  ASSERT_TRUE(testing::ReadsInto(kTwoComponents, &graph));
  const std::vector<std::vector<int>> components = graph.ConnectedComponents();
  ASSERT_EQ(components.size(), 2u);
  EXPECT_THAT(components[0],
              ElementsAre(graph.VertexIndex(0), graph.VertexIndex(1), graph.VertexIndex(2)));
  EXPECT_THAT(components[1],
              ElementsAre(graph.VertexIndex(5), graph.VertexIndex(6), graph.VertexIndex(7)));

  const PoseGraph before = graph;
  OptimizerSummary summary;
  const Status status = Optimize(&graph, OptimizerOptions(), &summary);
  ASSERT_TRUE(status.ok()) << status.ToString();
  EXPECT_EQ(summary.components, 2);
  EXPECT_THAT(summary.constant_vertices, ElementsAre(0, 6));
  EXPECT_TRUE(summary.converged) << summary.termination;
  EXPECT_LT(summary.final_chi2, summary.initial_chi2);
  for (VertexId id : {0, 6}) {
    EXPECT_TRUE(SameEstimate(*graph.FindVertex(id), *before.FindVertex(id)))
        << "constant vertex " << id;
  }
  for (VertexId id : {1, 2, 5, 7}) {
    EXPECT_FALSE(SameEstimate(*graph.FindVertex(id), *before.FindVertex(id)))
        << "free vertex " << id;
  }
}

TEST(OptimizerTest, TheSummaryIsOptional) {
  PoseGraph graph(&BuiltinRegistry());
  ASSERT_TRUE(testing::ReadsInto(kTwoComponents, &graph));
  PoseGraph with_summary = graph;
  OptimizerSummary summary;
  ASSERT_TRUE(Optimize(&with_summary, OptimizerOptions(), &summary).ok());
  ASSERT_TRUE(Optimize(&graph, OptimizerOptions(), nullptr).ok());
  double chi2 = -1.0;
  ASSERT_TRUE(ComputeChi2(graph, &chi2).ok());
  EXPECT_DOUBLE_EQ(chi2, summary.final_chi2);
  EXPECT_EQ(Optimize(nullptr, OptimizerOptions(), &summary).code(), Status::Code::kInvalidArgument);
}

TEST(OptimizerGaugeTest, SE3ConstantVerticesDoNotMove) {
  // Two SE3 components; the quaternions in the file are not unit norm.
  const std::string info = " 100 0 0 0 0 0 100 0 0 0 0 100 0 0 0 400 0 0 400 0 400";
  const std::string text =
      "VERTEX_SE3:QUAT 3 0.1 0.2 0.3 0.1 0.2 0.3 0.8\n"
      "VERTEX_SE3:QUAT 4 1.1 0.2 0.3 0.15 0.2 0.3 0.8\n"
      "VERTEX_SE3:QUAT 5 2.1 0.3 0.3 0.1 0.25 0.3 0.8\n"
      "VERTEX_SE3:QUAT 8 5 5 5 -0.3 0.3 0.7 0.11\n"
      "VERTEX_SE3:QUAT 9 6 5 5 -0.3 0.3 0.7 0.13\n"
      "EDGE_SE3:QUAT 3 4 1 0 0 0 0 0 1" +
      info + "\n" + "EDGE_SE3:QUAT 4 5 1 0 0 0 0 0 1" + info + "\n" +
      "EDGE_SE3:QUAT 3 5 2 0.1 0 0 0.01 0 1" + info + "\n" + "EDGE_SE3:QUAT 8 9 1 0 0 0.01 0 0 1" +
      info + "\n";
  PoseGraph graph(&BuiltinRegistry());
  ASSERT_TRUE(testing::ReadsInto(text, &graph));
  const PoseGraph before = graph;
  OptimizerSummary summary;
  ASSERT_TRUE(Optimize(&graph, OptimizerOptions(), &summary).ok());
  EXPECT_EQ(summary.components, 2);
  EXPECT_THAT(summary.constant_vertices, ElementsAre(3, 8));
  for (VertexId id : {3, 8}) {
    const Vertex& now = *graph.FindVertex(id);
    const Vertex& then = *before.FindVertex(id);
    for (int k = 0; k < 7; ++k) {
      EXPECT_EQ(now.estimate[k], then.estimate[k]) << "constant vertex " << id << " entry " << k;
    }
  }
  // ... and so their lines still come back verbatim.
  std::ostringstream out;
  WriteG2oToStream(graph, out);
  EXPECT_THAT(out.str(), HasSubstr("VERTEX_SE3:QUAT 3 0.1 0.2 0.3 0.1 0.2 0.3 0.8\n"));
  EXPECT_THAT(out.str(), HasSubstr("VERTEX_SE3:QUAT 8 5 5 5 -0.3 0.3 0.7 0.11\n"));
}

TEST(OptimizerGaugeTest, SeveralFixedVerticesAreAllConstant) {
  PoseGraph graph(&BuiltinRegistry());
  ASSERT_TRUE(testing::ReadsInto(std::string(kTwoComponents) + "FIX 1 2\n", &graph));
  OptimizerSummary summary;
  ASSERT_TRUE(Optimize(&graph, OptimizerOptions(), &summary).ok());
  EXPECT_THAT(summary.constant_vertices, ElementsAre(1, 2, 6));
}

// A user-defined absolute prior on an SE2 pose, registered like a built-in.
struct PriorSE2Error {
  Eigen::Vector3d z;
  Eigen::Matrix3d sqrt_information;
  template <typename T>
  bool operator()(const T* x, T* residual) const {
    const T e[3] = {x[0] - z[0], x[1] - z[1], x[2] - z[2]};
    for (int i = 0; i < 3; ++i) {
      residual[i] = sqrt_information(i, 0) * e[0] + sqrt_information(i, 1) * e[1] +
                    sqrt_information(i, 2) * e[2];
    }
    return true;
  }
};

FactorType PriorSE2Type() {
  FactorType type;
  type.name = "test_prior_se2";
  type.tag = "TEST_PRIOR_SE2";
  type.vertex_types = {kVertexSE2Tag};
  type.measurement_size = 3;
  type.error_size = 3;
  type.is_absolute = true;
  type.make_cost = [](const Factor& factor) -> std::unique_ptr<ceres::CostFunction> {
    auto* functor = new PriorSE2Error{Eigen::Vector3d(factor.measurement.data()),
                                      UpperCholeskyFactor(factor.information)};
    return std::make_unique<ceres::AutoDiffCostFunction<PriorSE2Error, 3, 3>>(functor);
  };
  return type;
}

TEST(OptimizerGaugeTest, ComponentsWithAbsolutePriorsHaveNothingFixed) {
  FactorRegistry registry;
  ASSERT_TRUE(RegisterBuiltinFactors(&registry).ok());
  ASSERT_TRUE(registry.Register(PriorSE2Type()).ok());
  PoseGraph graph(&registry);
  ASSERT_TRUE(
      testing::ReadsInto("VERTEX_SE2 0 0.5 0.5 0.1\n"
                         "VERTEX_SE2 1 1.2 0.1 0.05\n"
                         "VERTEX_SE2 2 2.1 -0.2 0.1\n"
                         "VERTEX_SE2 5 10 10 1\n"
                         "VERTEX_SE2 6 11 10.5 1.2\n"
                         "EDGE_SE2 0 1 1 0 0 100 0 0 100 0 400\n"
                         "EDGE_SE2 1 2 1 0 0 100 0 0 100 0 400\n"
                         "EDGE_SE2 5 6 1 0 0 100 0 0 100 0 400\n"
                         "TEST_PRIOR_SE2 1 1 0 0 1000 0 0 1000 0 1000\n",
                         &graph));
  const PoseGraph before = graph;
  OptimizerSummary summary;
  ASSERT_TRUE(Optimize(&graph, OptimizerOptions(), &summary).ok());
  EXPECT_EQ(summary.components, 2);
  EXPECT_THAT(summary.constant_vertices, ElementsAre(5));  // only the component without a prior
  EXPECT_FALSE(SameEstimate(*graph.FindVertex(0), *before.FindVertex(0)));
  const Vertex* v1 = graph.FindVertex(1);
  EXPECT_NEAR(v1->estimate[0], 1.0, 1e-6);
  EXPECT_NEAR(v1->estimate[1], 0.0, 1e-6);
  EXPECT_NEAR(graph.FindVertex(0)->estimate[0], 0.0, 1e-6);
  EXPECT_NEAR(graph.FindVertex(2)->estimate[0], 2.0, 1e-6);
  EXPECT_LT(summary.final_chi2, 1e-9);
}

// ---------------------------------------------------------------------------------------------
// Options and preconditions.

TEST(OptimizerOptionsTest, ValidateRejectsBadValues) {
  EXPECT_TRUE(OptimizerOptions().Validate().ok());
  const double nan = std::nan("");
  std::vector<std::pair<std::string, OptimizerOptions>> bad;
  OptimizerOptions o;
  o.max_iterations = -1;
  bad.emplace_back("max_iterations", o);
  o = OptimizerOptions();
  o.num_threads = 0;
  bad.emplace_back("num_threads", o);
  o = OptimizerOptions();
  o.num_threads = -4;
  bad.emplace_back("num_threads", o);
  o = OptimizerOptions();
  o.function_tolerance = -1e-6;
  bad.emplace_back("tolerance", o);
  o = OptimizerOptions();
  o.gradient_tolerance = nan;
  bad.emplace_back("tolerance", o);
  o = OptimizerOptions();
  o.parameter_tolerance = -std::numeric_limits<double>::infinity();
  bad.emplace_back("tolerance", o);
  o = OptimizerOptions();
  o.initial_trust_region_radius = 0.0;
  bad.emplace_back("initial_trust_region_radius", o);
  o = OptimizerOptions();
  o.initial_trust_region_radius = nan;
  bad.emplace_back("initial_trust_region_radius", o);

  SimulationOptions simulation;
  simulation.pose_count = 10;
  simulation.poses_per_ring = 5;
  PoseGraph graph = testing::Simulated(testing::InWorld(World::kManhattan, simulation));
  const PoseGraph before = graph;
  for (const auto& [field, options] : bad) {
    const Status status = options.Validate();
    EXPECT_FALSE(status.ok()) << field;
    EXPECT_THAT(status.message(), HasSubstr(field));
    OptimizerSummary summary;
    EXPECT_FALSE(Optimize(&graph, options, &summary).ok()) << field;
    for (size_t i = 0; i < graph.vertices().size(); ++i) {
      EXPECT_TRUE(SameEstimate(graph.vertices()[i], before.vertices()[i]));
    }
  }
}

TEST(OptimizerSummaryTest, TraceFollowsTheIterations) {
  SimulationOptions simulation;
  simulation.pose_count = 40;
  simulation.poses_per_ring = 10;
  PoseGraph graph = testing::Simulated(simulation);
  OptimizerSummary summary;
  ASSERT_TRUE(Optimize(&graph, OptimizerOptions(), &summary).ok());
  ASSERT_EQ(summary.trace.size(), static_cast<size_t>(summary.iterations) + 1);
  EXPECT_EQ(summary.trace[0].iteration, 0);
  EXPECT_NEAR(summary.trace[0].chi2, summary.initial_chi2, 1e-12 * summary.initial_chi2);
  EXPECT_NEAR(summary.trace.back().chi2, summary.final_chi2, 1e-12 * summary.initial_chi2);
  for (size_t i = 1; i < summary.trace.size(); ++i) {
    EXPECT_EQ(summary.trace[i].iteration, static_cast<int>(i));
    EXPECT_LE(summary.trace[i].chi2, summary.trace[i - 1].chi2) << i;  // the current point's chi2
    EXPECT_GE(summary.trace[i].seconds, summary.trace[i - 1].seconds) << i;
  }
}

TEST(OptimizerOptionsTest, ParseNames) {
  OptimizerOptions::Algorithm algorithm;
  EXPECT_TRUE(ParseAlgorithm("gn", &algorithm).ok());
  EXPECT_EQ(algorithm, OptimizerOptions::Algorithm::kGaussNewton);
  EXPECT_FALSE(ParseAlgorithm("newton", &algorithm).ok());
  EXPECT_FALSE(ParseAlgorithm("", &algorithm).ok());
  OptimizerOptions::SparseLibrary library;
  EXPECT_TRUE(ParseSparseLibrary("eigen", &library).ok());
  EXPECT_EQ(library, OptimizerOptions::SparseLibrary::kEigen);
  EXPECT_FALSE(ParseSparseLibrary("cxsparse", &library).ok());
  for (auto value :
       {OptimizerOptions::SparseLibrary::kSuiteSparse, OptimizerOptions::SparseLibrary::kEigen}) {
    ASSERT_TRUE(ParseSparseLibrary(SparseLibraryName(value), &library).ok());
    EXPECT_EQ(library, value);
  }
  for (auto value :
       {OptimizerOptions::Algorithm::kLevenbergMarquardt, OptimizerOptions::Algorithm::kGaussNewton,
        OptimizerOptions::Algorithm::kDogleg}) {
    ASSERT_TRUE(ParseAlgorithm(AlgorithmName(value), &algorithm).ok());
    EXPECT_EQ(algorithm, value);
  }
}

TEST(OptimizerOptionsTest, OrderingNamesRoundTrip) {
  testing::ExpectNamesRoundTrip(
      &ParseOrdering, &OrderingName,
      {OptimizerOptions::Ordering::kAuto, OptimizerOptions::Ordering::kCeres,
       OptimizerOptions::Ordering::kNestedDissection},
      "nesdis");
}

TEST(OptimizerPreconditionTest, GraphWithoutFactorsIsAnError) {
  PoseGraph empty(&BuiltinRegistry());
  OptimizerSummary summary;
  EXPECT_FALSE(Optimize(&empty, OptimizerOptions(), &summary).ok());

  PoseGraph vertices_only(&BuiltinRegistry());
  const double x[3] = {1, 2, 0.5};
  ASSERT_TRUE(vertices_only.AddVertex(0, VertexKind::kSE2, x).ok());
  ASSERT_TRUE(vertices_only.AddVertex(1, VertexKind::kSE2, x).ok());
  const Status status = Optimize(&vertices_only, OptimizerOptions(), &summary);
  EXPECT_FALSE(status.ok());
  EXPECT_THAT(status.message(), HasSubstr("no factors"));
  EXPECT_EQ(vertices_only.FindVertex(1)->estimate[0], 1.0);
}

// A user factor whose cost does not have the declared shape must give a Status, not a Ceres
// CHECK failure.
TEST(OptimizerPreconditionTest, MisshapenUserCostIsAnErrorNotACrash) {
  for (int variant = 0; variant < 2; ++variant) {
    FactorRegistry registry;
    ASSERT_TRUE(RegisterBuiltinFactors(&registry).ok());
    FactorType type = PriorSE2Type();
    type.tag = "TEST_BAD_COST";
    if (variant == 0) {
      type.make_cost = [](const Factor& factor) -> std::unique_ptr<ceres::CostFunction> {
        auto* functor = new PriorSE2Error{Eigen::Vector3d(factor.measurement.data()),
                                          Eigen::Matrix3d::Identity()};
        return std::make_unique<ceres::AutoDiffCostFunction<PriorSE2Error, 2, 3>>(functor);
      };
    } else {
      type.make_cost = [](const Factor&) { return std::unique_ptr<ceres::CostFunction>(); };
    }
    ASSERT_TRUE(registry.Register(type).ok());
    PoseGraph graph(&registry);
    ASSERT_TRUE(testing::ReadsInto(
        "VERTEX_SE2 0 0 0 0\nVERTEX_SE2 1 1 0 0\nEDGE_SE2 0 1 1 0 0 1 0 0 1 0 1\n"
        "TEST_BAD_COST 1 1 0 0 1 0 0 1 0 1\n",
        &graph));
    OptimizerSummary summary;
    const Status status = Optimize(&graph, OptimizerOptions(), &summary);
    EXPECT_FALSE(status.ok()) << variant;
    EXPECT_THAT(status.message(), HasSubstr("TEST_BAD_COST"));
    double chi2 = 0;
    EXPECT_FALSE(ComputeChi2(graph, &chi2).ok());
  }
}

// A user cost that writes a non-finite residual, or leaves one unwritten: ComputeChi2 names the
// factor instead of summing garbage.
struct NonFiniteError {
  bool write_all = true;
  template <typename T>
  bool operator()(const T* x, T* residual) const {
    residual[0] = x[0];
    if (write_all) {
      residual[1] = T(std::numeric_limits<double>::infinity());
      residual[2] = x[2];
    } else {
      residual[1] = x[1];  // residual[2] never written
    }
    return true;
  }
};

TEST(ComputeChi2Test, NonFiniteOrUnwrittenResidualIsAnError) {
  for (bool write_all : {true, false}) {
    FactorRegistry registry;
    ASSERT_TRUE(RegisterBuiltinFactors(&registry).ok());
    FactorType type = PriorSE2Type();
    type.tag = "TEST_NONFINITE";
    type.make_cost = [write_all](const Factor&) -> std::unique_ptr<ceres::CostFunction> {
      return std::make_unique<ceres::AutoDiffCostFunction<NonFiniteError, 3, 3>>(
          new NonFiniteError{write_all});
    };
    ASSERT_TRUE(registry.Register(type).ok());
    PoseGraph graph(&registry);
    ASSERT_TRUE(
        testing::ReadsInto("VERTEX_SE2 0 0 0 0\nTEST_NONFINITE 0 1 0 0 1 0 0 1 0 1\n", &graph));
    double chi2 = 0;
    const Status status = ComputeChi2(graph, &chi2);
    EXPECT_EQ(status.code(), Status::Code::kInternal);
    EXPECT_THAT(status.message(), HasSubstr("TEST_NONFINITE"));
  }
}

// A solve that fails after the initial guess was applied leaves the estimates as they were.
TEST(OptimizerFailureTest, RestoresTheEstimatesAfterAGuess) {
  FactorRegistry registry;
  ASSERT_TRUE(RegisterBuiltinFactors(&registry).ok());
  FactorType type = PriorSE2Type();
  type.tag = "TEST_NONFINITE";
  type.make_cost = [](const Factor&) -> std::unique_ptr<ceres::CostFunction> {
    return std::make_unique<ceres::AutoDiffCostFunction<NonFiniteError, 3, 3>>(
        new NonFiniteError{true});
  };
  ASSERT_TRUE(registry.Register(type).ok());
  PoseGraph graph(&registry);
  ASSERT_TRUE(
      testing::ReadsInto("VERTEX_SE2 0 0 0 0\nVERTEX_SE2 1 3 1 0.4\nVERTEX_SE2 2 5 -2 1\n"
                         "EDGE_SE2 0 1 1 0 0 1 0 0 1 0 1\nEDGE_SE2 1 2 1 0 0 1 0 0 1 0 1\n"
                         "TEST_NONFINITE 2 1 0 0 1 0 0 1 0 1\n",
                         &graph));
  const PoseGraph before = graph;
  OptimizerOptions options;
  options.initial_guess = InitialGuess::kChordal;  // moves vertices 1 and 2, then Ceres fails
  options.minimizer = OptimizerOptions::Minimizer::kCeres;
  PoseGraph chordal = graph;
  ASSERT_TRUE(InitializeChordal(&chordal).ok());
  ASSERT_NE(chordal.vertices()[1].estimate, before.vertices()[1].estimate);  // the guess moves it
  OptimizerSummary summary;
  const Status status = Optimize(&graph, options, &summary);
  EXPECT_EQ(status.code(), Status::Code::kInternal);
  EXPECT_THAT(status.message(), HasSubstr("Ceres failed")) << status.ToString();
  EXPECT_EQ(summary.initial_guess.used, InitialGuess::kChordal);
  for (size_t v = 0; v < graph.vertices().size(); ++v) {
    EXPECT_EQ(graph.vertices()[v].estimate, before.vertices()[v].estimate) << "vertex " << v;
  }
}

TEST(OptimizerPreconditionTest, IsolatedVerticesKeepTheirEstimates) {
  PoseGraph graph(&BuiltinRegistry());
  ASSERT_TRUE(
      testing::ReadsInto("VERTEX_SE2 0 0 0 0\nVERTEX_SE2 1 1.5 0 0\nVERTEX_SE2 2 7 8 0.9\n"
                         "EDGE_SE2 0 1 1 0 0 1 0 0 1 0 1\n",
                         &graph));
  OptimizerSummary summary;
  ASSERT_TRUE(Optimize(&graph, OptimizerOptions(), &summary).ok());
  EXPECT_EQ(summary.components, 1);
  EXPECT_NEAR(graph.FindVertex(1)->estimate[0], 1.0, 1e-6);
  EXPECT_EQ(graph.FindVertex(2)->estimate[0], 7.0);
  EXPECT_EQ(graph.FindVertex(2)->estimate[2], 0.9);
}

}  // namespace
}  // namespace cairn
