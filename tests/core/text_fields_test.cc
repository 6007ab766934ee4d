// Field splitting, the readers' line loop, strict number parsing, shortest exact number
// formatting.
#include "cairn/core/text_fields.h"

#include <cstdlib>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "gmock/gmock.h"
#include "gtest/gtest.h"

namespace cairn {
namespace {

using ::testing::ElementsAre;
using ::testing::HasSubstr;

TEST(TextFieldsTest, SplitFieldsOnSpacesTabsAndCarriageReturns) {
  EXPECT_THAT(SplitFields("  EDGE_SE2\t0  1 \r"), ElementsAre("EDGE_SE2", "0", "1"));
  EXPECT_TRUE(SplitFields("").empty());
  EXPECT_TRUE(SplitFields(" \t \r").empty());
  EXPECT_THAT(SplitFields("a"), ElementsAre("a"));
}

TEST(TextFieldsTest, ForEachDataLineSkipsBlankAndCommentLines) {
  std::istringstream in("A 1\r\n\n   \n# comment\n  #also\nB 2 3\n");
  std::vector<int> lines;
  std::vector<std::string> texts;
  int count = 0;
  const Status status = ForEachDataLine(
      in, "f.txt",
      [&](int line, const std::vector<std::string_view>& fields, const std::string& text) {
        lines.push_back(line);
        texts.push_back(text);
        EXPECT_FALSE(fields.empty());
        return Status::Ok();
      },
      &count);
  ASSERT_TRUE(status.ok()) << status.ToString();
  EXPECT_THAT(lines, ElementsAre(1, 6));
  EXPECT_THAT(texts, ElementsAre("A 1", "B 2 3"));  // no trailing CR
  EXPECT_EQ(count, 6);
}

TEST(TextFieldsTest, ForEachDataLineStopsAtTheFirstError) {
  std::istringstream in("A\nB\nC\n");
  int visited = 0, count = -1;
  const Status status = ForEachDataLine(
      in, "f.txt",
      [&](int line, const std::vector<std::string_view>&, const std::string&) {
        ++visited;
        return line == 2 ? Status::InvalidArgument("bad line 2") : Status::Ok();
      },
      &count);
  EXPECT_EQ(status.message(), "bad line 2");
  EXPECT_EQ(visited, 2);
  EXPECT_EQ(count, -1);  // only set on success
}

TEST(TextFieldsTest, ForEachDataLineReportsABrokenStream) {
  std::istringstream in("A\n");
  in.setstate(std::ios::badbit);
  const Status status = ForEachDataLine(
      in, "f.txt",
      [](int, const std::vector<std::string_view>&, const std::string&) { return Status::Ok(); });
  EXPECT_EQ(status.code(), Status::Code::kIoError);
  EXPECT_THAT(status.message(), HasSubstr("f.txt: read failed after line 0"));
}

TEST(TextFieldsTest, ParseFiniteDoubleAcceptsNumbers) {
  double value = 0.0;
  ASSERT_TRUE(ParseFiniteDouble("1.5", &value).ok());
  EXPECT_EQ(value, 1.5);
  ASSERT_TRUE(ParseFiniteDouble("+2", &value).ok());
  EXPECT_EQ(value, 2.0);
  ASSERT_TRUE(ParseFiniteDouble("-3e2", &value).ok());
  EXPECT_EQ(value, -300.0);
  ASSERT_TRUE(ParseFiniteDouble("0.1", &value).ok());
  EXPECT_EQ(value, 0.1);
  ASSERT_TRUE(ParseFiniteDouble("-0", &value).ok());
  EXPECT_EQ(value, 0.0);
}

TEST(TextFieldsTest, ParseFiniteDoubleRejectsNonNumbersAndNonFinite) {
  for (const char* field : {"abc", "", "1.5x", "1..2", "--1", "+", "0x10", "nan", "NaN", "-nan",
                            "inf", "-inf", "+inf", "infinity", "1e400", "-1e999", "+-5", "++5"}) {
    double value = 0.0;
    const Status status = ParseFiniteDouble(field, &value);
    EXPECT_FALSE(status.ok()) << "'" << field << "'";
    EXPECT_THAT(status.message(), HasSubstr("'" + std::string(field) + "'"));
  }
}

TEST(TextFieldsTest, ParseVertexId) {
  VertexId id = 0;
  ASSERT_TRUE(ParseVertexId("42", &id).ok());
  EXPECT_EQ(id, 42);
  ASSERT_TRUE(ParseVertexId("-7", &id).ok());
  EXPECT_EQ(id, -7);
  ASSERT_TRUE(ParseVertexId("9000000000", &id).ok());
  EXPECT_EQ(id, 9000000000LL);
  for (const char* field : {"", "1.5", "x", "1e3", "12a", "99999999999999999999"}) {
    EXPECT_FALSE(ParseVertexId(field, &id).ok()) << "'" << field << "'";
  }
}

TEST(TextFieldsTest, FormatDoubleIsShortestAndExact) {
  EXPECT_EQ(FormatDouble(0.1), "0.1");
  EXPECT_EQ(FormatDouble(0.1 + 0.2), "0.30000000000000004");
  EXPECT_EQ(FormatDouble(1.0), "1");
  EXPECT_EQ(FormatDouble(-2.5), "-2.5");
  EXPECT_EQ(FormatDouble(100.0), "100");
  std::mt19937_64 rng(9);
  std::uniform_real_distribution<double> uniform(-1e3, 1e3);
  for (int i = 0; i < 2000; ++i) {
    const double value = i % 2 == 0 ? uniform(rng) : uniform(rng) * 1e-200;
    const std::string text = FormatDouble(value);
    EXPECT_EQ(std::strtod(text.c_str(), nullptr), value) << text;
    double parsed = 0.0;
    ASSERT_TRUE(ParseFiniteDouble(text, &parsed).ok()) << text;
    EXPECT_EQ(parsed, value);
  }
}

// File text reaches stderr through messages: no raw control bytes (a terminal escape), no
// megabytes (issue: a bad 50 MB field was copied whole).
TEST(TextFieldsTest, MessagesEscapeControlBytesAndCutLongFields) {
  EXPECT_EQ(EscapeForMessage("plain 1.5"), "plain 1.5");
  EXPECT_EQ(EscapeForMessage("\x1b[2J\x7f\xc3\xa9\n"), "\\x1b[2J\\x7f\\xc3\\xa9\\x0a");
  const std::string long_field(50'000'000, '9');
  EXPECT_EQ(EscapeForMessage(long_field),
            std::string(kMessageTextBytes, '9') + "...(50000000 bytes)");

  double value = 0.0;
  const Status escape = ParseFiniteDouble("\x1b]0;owned\x07", &value);
  EXPECT_EQ(escape.message(), "not a number: '\\x1b]0;owned\\x07'");
  const Status huge = ParseFiniteDouble(long_field + "x", &value);
  EXPECT_LT(huge.message().size(), 200u);
  EXPECT_THAT(huge.message(), HasSubstr("...(50000001 bytes)"));
  VertexId id = 0;
  EXPECT_THAT(ParseVertexId("\x1b[31m7", &id).message(), HasSubstr("'\\x1b[31m7'"));
}

}  // namespace
}  // namespace cairn
