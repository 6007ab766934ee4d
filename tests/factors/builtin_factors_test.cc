// The built-in factor types as registered: their tags and shapes, spanning-tree predictions
// agree with the costs, measurement normalization, and the default file layout round trip per
// tag.
#include "cairn/factors/builtin_factors.h"

#include <algorithm>
#include <memory>
#include <random>

#include "builtin_test_util.h"
#include "cairn/core/factor_registry.h"
#include "cairn/core/pose.h"
#include "cairn/core/text_fields.h"
#include "cairn/core/variable_type.h"
#include "cairn/factors/loop_cycle.h"
#include "cairn/factors/point_observation.h"
#include "cairn/factors/pose_prior.h"
#include "cairn/factors/pose_variables.h"
#include "cairn/factors/position_prior.h"
#include "cairn/factors/relative_pose_se2.h"
#include "cairn/factors/relative_pose_se3.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"

namespace cairn {
namespace {

using testing::BuiltinRegistry;
using ::testing::HasSubstr;
using testing::RandomQuaternion;
using testing::Uniform;

TEST(FactorRegistryTest, BuiltinsAreRegisteredExplicitly) {
  FactorRegistry registry;
  EXPECT_TRUE(registry.Tags().empty());
  EXPECT_EQ(registry.Find("EDGE_SE2"), nullptr);
  ASSERT_TRUE(RegisterBuiltinFactors(&registry).ok());
  EXPECT_THAT(registry.Tags(), ::testing::ElementsAre(
                                   "EDGE_PRIOR_SE2", "EDGE_PRIOR_SE2_XY", "EDGE_SE2", "EDGE_SE2_XY",
                                   "EDGE_SE3:QUAT", "EDGE_SE3_PRIOR", "EDGE_SE3_TRACKXYZ",
                                   "EDGE_SE3_XYZ_PRIOR", "LOOP_CYCLE_SE2", "LOOP_CYCLE_SE3"));
  const FactorType* se2 = registry.Find("EDGE_SE2");
  ASSERT_NE(se2, nullptr);
  EXPECT_EQ(se2->error_size, 3);
  EXPECT_EQ(se2->measurement_size, 3);
  EXPECT_THAT(se2->vertex_types, ::testing::ElementsAre(kVertexSE2Tag, kVertexSE2Tag));
  EXPECT_FALSE(se2->is_absolute);
  const FactorType* se3 = registry.Find("EDGE_SE3:QUAT");
  ASSERT_NE(se3, nullptr);
  EXPECT_EQ(se3->error_size, 6);
  EXPECT_EQ(se3->measurement_size, 7);
  EXPECT_THAT(se3->vertex_types, ::testing::ElementsAre(kVertexSE3Tag, kVertexSE3Tag));
  // Twice is an error: the tags are taken.
  const Status again = RegisterBuiltinFactors(&registry);
  EXPECT_FALSE(again.ok());
  EXPECT_THAT(again.message(), HasSubstr("already registered"));
}

double Cost(const FactorType& type, const Factor& factor, const double* a, const double* b) {
  const std::unique_ptr<ceres::CostFunction> cost = type.make_cost(factor);
  const double* parameters[2] = {a, b};
  Eigen::VectorXd residual(type.error_size);
  EXPECT_TRUE(cost->Evaluate(parameters, residual.data(), nullptr));
  return residual.squaredNorm();
}

TEST(BuiltinFactorsTest, PredictionsSatisfyTheFactor) {
  std::mt19937 rng(10);
  const FactorType& se2 = *BuiltinRegistry().Find("EDGE_SE2");
  const FactorType& se3 = *BuiltinRegistry().Find("EDGE_SE3:QUAT");
  for (int trial = 0; trial < 20; ++trial) {
    const Factor f2 = MakeFactor("EDGE_SE2", {3, 8},
                                 {Uniform(&rng, -3, 3), Uniform(&rng, -3, 3), Uniform(&rng, -3, 3)},
                                 testing::RandomInformation(3, &rng, 10.0));
    const double a2[3] = {Uniform(&rng, -5, 5), Uniform(&rng, -5, 5), Uniform(&rng, -3, 3)};
    double b2[3], back2[3];
    se2.predict_forward(f2, a2, b2);
    EXPECT_LT(Cost(se2, f2, a2, b2), 1e-20);
    se2.predict_backward(f2, b2, back2);
    EXPECT_LT(Cost(se2, f2, back2, b2), 1e-20);
    EXPECT_NEAR(back2[0], a2[0], 1e-12);
    EXPECT_NEAR(WrapAngle(back2[2] - a2[2]), 0.0, 1e-12);

    const Eigen::Quaterniond qz = RandomQuaternion(&rng);
    const Factor f3 = MakeFactor("EDGE_SE3:QUAT", {3, 8},
                                 {Uniform(&rng, -3, 3), Uniform(&rng, -3, 3), Uniform(&rng, -3, 3),
                                  qz.x(), qz.y(), qz.z(), qz.w()},
                                 testing::RandomInformation(6, &rng, 10.0));
    double a3[7] = {Uniform(&rng, -5, 5), Uniform(&rng, -5, 5), Uniform(&rng, -5, 5)};
    const Eigen::Quaterniond qa = RandomQuaternion(&rng);
    for (int k = 0; k < 4; ++k) a3[3 + k] = qa.coeffs()[k];
    double b3[7], back3[7];
    se3.predict_forward(f3, a3, b3);
    EXPECT_LT(Cost(se3, f3, a3, b3), 1e-20);
    se3.predict_backward(f3, b3, back3);
    EXPECT_LT(Cost(se3, f3, back3, b3), 1e-20);
  }
}

TEST(BuiltinFactorsTest, SE3MeasurementQuaternionIsNormalizedOrRejected) {
  const FactorType& se3 = *BuiltinRegistry().Find("EDGE_SE3:QUAT");
  ASSERT_TRUE(se3.normalize_measurement);
  std::vector<double> m = {1, 2, 3, 0, 0, 3, 4};
  ASSERT_TRUE(se3.normalize_measurement(&m).ok());
  EXPECT_DOUBLE_EQ(m[5], 0.6);
  EXPECT_DOUBLE_EQ(m[6], 0.8);
  EXPECT_EQ(m[0], 1.0);
  std::vector<double> zero = {1, 2, 3, 0, 0, 0, 0};
  const Status status = se3.normalize_measurement(&zero);
  EXPECT_FALSE(status.ok());
  EXPECT_THAT(status.message(), HasSubstr("quaternion is zero"));
}

// Each factor's header declares its descriptor; RegisterBuiltinFactors registers exactly those.
TEST(BuiltinFactorsTest, EachDescriptorIsTheRegisteredType) {
  const std::vector<FactorType> descriptors = {RelativePoseSE2Type(),     RelativePoseSE3Type(),
                                               PosePriorSE2Type(),        PosePriorSE3Type(),
                                               PositionPriorSE2Type(),    PositionPriorSE3Type(),
                                               PointObservationSE2Type(), PointObservationSE3Type(),
                                               LoopCycleSE2Type(),        LoopCycleSE3Type()};
  std::vector<std::string> tags;
  for (const FactorType& type : descriptors) {
    SCOPED_TRACE(type.tag);
    tags.push_back(type.tag);
    const FactorType* registered = BuiltinRegistry().Find(type.tag);
    ASSERT_NE(registered, nullptr);
    EXPECT_EQ(registered->name, type.name);
    EXPECT_EQ(registered->vertex_types, type.vertex_types);
    EXPECT_EQ(registered->measurement_size, type.measurement_size);
    EXPECT_EQ(registered->error_size, type.error_size);
    EXPECT_EQ(registered->relative_pose, type.relative_pose);
    EXPECT_EQ(registered->is_absolute, type.is_absolute);
    EXPECT_EQ(registered->position_only, type.position_only);
    EXPECT_EQ(registered->carries_se3_offset, type.carries_se3_offset);
    EXPECT_EQ(static_cast<bool>(registered->normalize_measurement),
              static_cast<bool>(type.normalize_measurement));
    EXPECT_EQ(static_cast<bool>(registered->predict_absolute),
              static_cast<bool>(type.predict_absolute));
  }
  std::sort(tags.begin(), tags.end());
  EXPECT_EQ(tags, BuiltinRegistry().Tags());
}

// The SE3 pose factors' measurements and VERTEX_SE3:QUAT's estimates share one normalization.
TEST(BuiltinFactorsTest, SE3MeasurementsAreNormalizedAsVertices) {
  std::mt19937 rng(13);
  const VariableType vertex = PoseSE3VariableType();
  for (const char* tag : {kRelativePoseSE3Tag, kPosePriorSE3Tag}) {
    SCOPED_TRACE(tag);
    const FactorType& type = *BuiltinRegistry().Find(tag);
    for (int trial = 0; trial < 50; ++trial) {
      std::vector<double> measurement(7);
      for (double& value : measurement) value = Uniform(&rng, -3, 3);
      std::vector<double> estimate = measurement;
      ASSERT_TRUE(type.normalize_measurement(&measurement).ok());
      ASSERT_TRUE(NormalizeEstimate(vertex, estimate.data()).ok());
      EXPECT_EQ(measurement, estimate);
    }
    std::vector<double> zero = {1, 2, 3, 0, 0, 0, 0};
    EXPECT_THAT(type.normalize_measurement(&zero).message(),
                HasSubstr("measurement quaternion is zero or not normalizable"));
  }
}

TEST(BuiltinFactorsTest, DefaultLayoutRoundTripPerTag) {
  std::mt19937 rng(12);
  for (const std::string tag : {"EDGE_SE2", "EDGE_SE3:QUAT"}) {
    SCOPED_TRACE(tag);
    const FactorType& type = *BuiltinRegistry().Find(tag);
    std::vector<double> measurement(type.measurement_size);
    for (double& v : measurement) v = Uniform(&rng, -2, 2);
    const Factor factor = MakeFactor(tag, {3, 8}, measurement,
                                     testing::RandomInformation(type.error_size, &rng, 7.0));
    const std::string line = type.write ? type.write(factor) : WriteFactorFields(type, factor);
    Factor parsed;
    const Status status = type.parse ? type.parse(SplitFields(line), &parsed)
                                     : ParseFactorFields(type, SplitFields(line), &parsed);
    ASSERT_TRUE(status.ok()) << status.ToString();
    EXPECT_EQ(parsed.vertices, factor.vertices);
    EXPECT_EQ(parsed.measurement, factor.measurement);
    // Only the upper triangle is written: the symmetric matrix comes back exactly.
    Eigen::MatrixXd upper_symmetric = factor.information;
    for (int i = 0; i < type.error_size; ++i) {
      for (int j = 0; j < i; ++j) upper_symmetric(i, j) = upper_symmetric(j, i);
    }
    EXPECT_EQ(parsed.information, upper_symmetric);
  }
}

}  // namespace
}  // namespace cairn
