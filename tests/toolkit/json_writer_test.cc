// JsonObject / JsonQuote.
#include "cairn/toolkit/json_writer.h"

#include <limits>

#include "gtest/gtest.h"

namespace cairn {
namespace {

TEST(JsonWriterTest, FieldsInOrderWithTypes) {
  JsonObject object;
  object.Add("name", "sphere").Add("chi2", 0.5).Add("iterations", 7).Add("converged", true);
  object.Add("bad", std::numeric_limits<double>::quiet_NaN());
  EXPECT_EQ(object.ToString(),
            "{\"name\": \"sphere\", \"chi2\": 0.5, \"iterations\": 7, \"converged\": true, "
            "\"bad\": null}");
}

TEST(JsonWriterTest, QuotesSpecialCharacters) {
  EXPECT_EQ(JsonQuote("a\"b\\c\nd\te"), "\"a\\\"b\\\\c\\nd\\te\"");
  EXPECT_EQ(JsonQuote(std::string("\x01", 1)), "\"\\u0001\"");
}

}  // namespace
}  // namespace cairn
