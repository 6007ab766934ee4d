#include "cairn/cli/json_output.h"

#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>
#include <string>
#include <vector>

#include "cairn/version.h"
#include "gtest/gtest.h"
#include "test_util.h"

namespace cairn::cli {
namespace {

struct Row {
  std::string name = "intel";
  int iterations = 4;
  double chi2 = 0.25;
};
CAIRN_CLI_JSON_FIELDS(Row, name, chi2)

TEST(JsonOutputTest, ObjectsAreCompactWithKeysInOrder) {
  const Json json = {{"name", "sphere"}, {"iterations", 7}, {"converged", true}, {"chi2", 0.5}};
  EXPECT_EQ(FormatJson(json),
            "{\"name\":\"sphere\",\"iterations\":7,\"converged\":true,\"chi2\":0.5}\n");
}

TEST(JsonOutputTest, ArraysHaveOneElementPerLine) {
  const Json rows = {{{"k", 1}}, {{"k", 2}}};
  EXPECT_EQ(FormatJson(rows), "[\n  {\"k\":1},\n  {\"k\":2}\n]\n");
  EXPECT_EQ(FormatJson(Json::array()), "[]\n");
}

TEST(JsonOutputTest, NumbersRoundTripAndNonFiniteOnesAreNull) {
  const double value = 0.1 + 0.2;  // 0.30000000000000004
  const Json json = {{"x", value},
                     {"nan", std::numeric_limits<double>::quiet_NaN()},
                     {"inf", std::numeric_limits<double>::infinity()}};
  const std::string text = FormatJson(json);
  EXPECT_EQ(text, "{\"x\":0.30000000000000004,\"nan\":null,\"inf\":null}\n");
  EXPECT_EQ(Json::parse(text)["x"].get<double>(), value);
}

TEST(JsonOutputTest, StringsAreEscapedAndInvalidUtf8Replaced) {
  EXPECT_EQ(FormatJson(Json("a\"b\\c\nd\te")), "\"a\\\"b\\\\c\\nd\\te\"\n");
  EXPECT_EQ(FormatJson(Json(std::string("\x01", 1))), "\"\\u0001\"\n");
  EXPECT_EQ(FormatJson(Json("caf\xe9")), "\"caf\xef\xbf\xbd\"\n");  // U+FFFD
}

TEST(JsonOutputTest, FieldsUnderTheirNamesInTheOrderListed) {
  const Row row;
  EXPECT_EQ(CAIRN_CLI_JSON_OF(row, iterations, name).dump(),
            "{\"iterations\":4,\"name\":\"intel\"}");
  const Json rows = std::vector<Row>(2);  // CAIRN_CLI_JSON_FIELDS' to_json
  EXPECT_EQ(FormatJson(rows),
            "[\n  {\"name\":\"intel\",\"chi2\":0.25},\n  {\"name\":\"intel\",\"chi2\":0.25}\n]\n");
}

TEST(JsonOutputTest, WritesTheFileOrNothingForAnEmptyPath) {
  const cairn::testing::ScratchDir dir;
  ASSERT_TRUE(WriteJson("", Json::array()).ok());
  EXPECT_TRUE(dir.List().empty());
  const Json json = {{"k", 1}, {"converged", true}};
  ASSERT_TRUE(WriteJson(dir.File("out.json"), json).ok());
  std::ifstream in(dir.File("out.json"));
  std::stringstream text;
  text << in.rdbuf();
  EXPECT_EQ(text.str(), "{\"schema_version\":" + std::to_string(CAIRN_JSON_SCHEMA_VERSION) +
                            ",\"k\":1,\"converged\":true}\n");
  EXPECT_FALSE(WriteJson(dir.File("no_such_dir/out.json"), json).ok());
}

TEST(JsonOutputTest, EveryObjectGetsTheSchemaVersionFirst) {
  Json stamped;
  ASSERT_TRUE(
      WithSchemaVersion({{{"converged", false}}, {{"k", 2}, {"converged", true}}}, &stamped).ok());
  EXPECT_EQ(stamped.dump(), "[{\"schema_version\":" + std::to_string(CAIRN_JSON_SCHEMA_VERSION) +
                                ",\"converged\":false},{\"schema_version\":" +
                                std::to_string(CAIRN_JSON_SCHEMA_VERSION) +
                                ",\"k\":2,\"converged\":true}]");
  EXPECT_EQ(CAIRN_JSON_SCHEMA_VERSION, 1);  // raising it is a decision: docs/tools.md says why
}

TEST(JsonOutputTest, ObjectsWithoutConvergedOrOtherShapesAreRefused) {
  const cairn::testing::ScratchDir dir;
  Json stamped;
  const Status missing = WriteJson(dir.File("out.json"), Json{{"k", 1}});
  EXPECT_FALSE(missing.ok());
  EXPECT_NE(missing.message().find("\"converged\""), std::string::npos) << missing.message();
  EXPECT_FALSE(WithSchemaVersion({{"converged", 1}}, &stamped).ok());  // not a boolean
  EXPECT_FALSE(WithSchemaVersion(Json::array({1, 2}), &stamped).ok());
  EXPECT_FALSE(WithSchemaVersion(Json("text"), &stamped).ok());
  EXPECT_FALSE(WriteJson("", Json{{"k", 1}}).ok());  // checked even when nothing is written
  EXPECT_TRUE(dir.List().empty());
}

}  // namespace
}  // namespace cairn::cli
