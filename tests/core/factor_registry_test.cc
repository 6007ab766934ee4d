// FactorRegistry: registration rules, lookup, and the default file layout
// (ParseFactorFields / WriteFactorFields). The built-in factor types' registration is tested in
// tests/factors/builtin_factors_test.cc.
#include "cairn/core/factor_registry.h"

#include <string_view>

#include "cairn/core/text_fields.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"

namespace cairn {
namespace {

using ::testing::ElementsAre;
using ::testing::HasSubstr;

FactorType MinimalType(const std::string& tag) {
  FactorType type;
  type.name = "minimal";
  type.tag = tag;
  type.vertex_types = {kVertexSE2Tag, kVertexSE2Tag};
  type.measurement_size = 3;
  type.error_size = 3;
  type.make_cost = [](const Factor&) { return std::unique_ptr<ceres::CostFunction>(); };
  return type;
}

TEST(FactorRegistryTest, RejectsInconsistentTypes) {
  FactorRegistry registry;
  ASSERT_TRUE(registry.Register(MinimalType("MINE")).ok());
  EXPECT_FALSE(registry.Register(MinimalType("MINE")).ok());
  EXPECT_FALSE(registry.Register(MinimalType("")).ok());
  FactorType no_cost = MinimalType("NO_COST");
  no_cost.make_cost = nullptr;
  EXPECT_THAT(registry.Register(no_cost).message(), HasSubstr("make_cost"));
  FactorType no_vertices = MinimalType("NO_VERTICES");
  no_vertices.vertex_types.clear();
  EXPECT_FALSE(registry.Register(no_vertices).ok());
  FactorType bad_size = MinimalType("BAD_SIZE");
  bad_size.error_size = 0;
  EXPECT_FALSE(registry.Register(bad_size).ok());
  FactorType parse_only = MinimalType("PARSE_ONLY");
  parse_only.parse = [](const std::vector<std::string_view>&, Factor*) { return Status::Ok(); };
  EXPECT_THAT(registry.Register(parse_only).message(), HasSubstr("write"));
  EXPECT_THAT(registry.Tags(), ElementsAre("MINE"));
}

TEST(FactorRegistryTest, DefaultLayoutParsesAndWrites) {
  const FactorType type = MinimalType("MINE");
  const std::vector<std::string_view> fields = SplitFields("4 9 0.5 -1 0.1 10 1 2 20 3 30");
  Factor factor;
  const Status status = ParseFactorFields(type, fields, &factor);
  ASSERT_TRUE(status.ok()) << status.ToString();
  EXPECT_EQ(factor.tag, "MINE");
  EXPECT_THAT(factor.vertices, ElementsAre(4, 9));
  EXPECT_THAT(factor.measurement, ElementsAre(0.5, -1.0, 0.1));
  Eigen::Matrix3d expected;
  expected << 10, 1, 2, 1, 20, 3, 2, 3, 30;
  EXPECT_EQ(factor.information, Eigen::MatrixXd(expected));
  EXPECT_EQ(WriteFactorFields(type, factor), "4 9 0.5 -1 0.1 10 1 2 20 3 30");

  Factor bad;
  EXPECT_THAT(ParseFactorFields(type, SplitFields("4 9 0.5"), &bad).message(),
              HasSubstr("expected 11 fields"));
  EXPECT_FALSE(ParseFactorFields(type, SplitFields("4 x 0.5 -1 0.1 10 1 2 20 3 30"), &bad).ok());
  EXPECT_FALSE(ParseFactorFields(type, SplitFields("4 9 0.5 -1 0.1 10 1 2 20 3 nan"), &bad).ok());
}

}  // namespace
}  // namespace cairn

namespace cairn {
namespace {

TEST(FactorRegistryTest, RejectsReservedTagsAndOversizedTypes) {
  FactorRegistry registry;
  for (const char* tag :
       {"VERTEX_SE2", "VERTEX_SE3:QUAT", "FIX", "PARAMS_SE3OFFSET", "#EDGE", "TWO WORDS"}) {
    EXPECT_FALSE(registry.Register(MinimalType(tag)).ok()) << tag;
  }
  FactorType huge = MinimalType("HUGE");
  huge.error_size = kMaxFactorErrorSize + 1;
  EXPECT_FALSE(registry.Register(huge).ok());
  FactorType long_measurement = MinimalType("LONG");
  long_measurement.measurement_size = kMaxFactorMeasurementSize + 1;
  EXPECT_FALSE(registry.Register(long_measurement).ok());
  EXPECT_TRUE(registry.Tags().empty());
}

}  // namespace
}  // namespace cairn

namespace cairn {
namespace {

TEST(FactorRegistryTest, MergeFromMovesAllTypesOrNone) {
  FactorRegistry target;
  ASSERT_TRUE(target.Register(MinimalType("MINE")).ok());
  FactorRegistry clashing;
  ASSERT_TRUE(clashing.Register(MinimalType("NEW")).ok());
  ASSERT_TRUE(clashing.Register(MinimalType("MINE")).ok());
  EXPECT_THAT(target.MergeFrom(&clashing).message(),
              HasSubstr("factor tag 'MINE' is already registered (by 'minimal')"));
  EXPECT_THAT(target.Tags(), ElementsAre("MINE"));
  EXPECT_THAT(clashing.Tags(), ElementsAre("MINE", "NEW"));

  FactorRegistry other;
  ASSERT_TRUE(other.Register(MinimalType("A")).ok());
  ASSERT_TRUE(other.Register(MinimalType("B")).ok());
  ASSERT_TRUE(target.MergeFrom(&other).ok());
  EXPECT_THAT(target.Tags(), ElementsAre("A", "B", "MINE"));
  EXPECT_TRUE(other.Tags().empty());
  ASSERT_NE(target.Find("B"), nullptr);
  EXPECT_TRUE(static_cast<bool>(target.Find("B")->make_cost));
}

}  // namespace
}  // namespace cairn
