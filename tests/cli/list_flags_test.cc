#include "cairn/cli/list_flags.h"

#include <cstdint>
#include <string>
#include <vector>

#include "gtest/gtest.h"

namespace cairn::cli {
namespace {

TEST(ListFlagsTest, SplitListTrimsAndDropsEmptyItems) {
  EXPECT_EQ(SplitList(" a, b,,c ,\t"), (std::vector<std::string>{"a", "b", "c"}));
  EXPECT_EQ(SplitList("x,x"), (std::vector<std::string>{"x", "x"}));  // repeats kept
  EXPECT_TRUE(SplitList("").empty());
  EXPECT_TRUE(SplitList(" , ").empty());
}

TEST(ListFlagsTest, ParsesNumberLists) {
  std::vector<double> values{9.0};
  ASSERT_TRUE(ParseNumberList("sigmas", "0.05, 1e-3,2", &values).ok());
  EXPECT_EQ(values, (std::vector<double>{0.05, 1e-3, 2.0}));
  ASSERT_TRUE(ParseNumberList("sigmas", "", &values).ok());
  EXPECT_TRUE(values.empty());
}

TEST(ListFlagsTest, RejectsAnItemThatIsNotANumber) {
  std::vector<double> values;
  const Status status = ParseNumberList("sigmas", "0.1,0.2x", &values);
  EXPECT_EQ(status.code(), Status::Code::kInvalidArgument);
  EXPECT_EQ(status.message(), "--sigmas: '0.2x' is not a number");
  EXPECT_FALSE(ParseNumberList("sigmas", "1e999", &values).ok());  // out of range
}

TEST(ListFlagsTest, ParsesIntegerLists) {
  std::vector<int64_t> values;
  ASSERT_TRUE(ParseIntegerList("ids", "3, 7,-12", &values).ok());
  EXPECT_EQ(values, (std::vector<int64_t>{3, 7, -12}));
  EXPECT_EQ(ParseIntegerList("ids", "3,1.5", &values).message(), "--ids: '1.5' is not an integer");
  EXPECT_FALSE(ParseIntegerList("ids", "99999999999999999999", &values).ok());  // out of range
}

}  // namespace
}  // namespace cairn::cli
