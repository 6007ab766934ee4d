// The enum name tables behind the Parse...() / ...Name() pairs: lookup both ways, the message
// listing the names in table order, the output untouched on failure.
#include "cairn/core/enum_names.h"

#include <string>

#include "gtest/gtest.h"

namespace cairn::internal {
namespace {

enum class Fruit { kApple, kPear, kPlum };

constexpr EnumName<Fruit> kFruitNames[] = {
    {Fruit::kApple, "apple"}, {Fruit::kPear, "pear"}, {Fruit::kPlum, "plum"}};

TEST(EnumNamesTest, ParsesEveryNameAndNamesEveryValue) {
  for (const EnumName<Fruit>& entry : kFruitNames) {
    Fruit fruit = Fruit::kApple;
    ASSERT_TRUE(ParseEnumName(entry.name, kFruitNames, "fruit", &fruit).ok()) << entry.name;
    EXPECT_EQ(fruit, entry.value);
    EXPECT_STREQ(EnumNameOf(entry.value, kFruitNames), entry.name);
  }
}

TEST(EnumNamesTest, UnknownNameListsTheKnownOnesAndLeavesTheValue) {
  Fruit fruit = Fruit::kPear;
  const Status status = ParseEnumName(std::string("Pear"), kFruitNames, "fruit", &fruit);
  EXPECT_EQ(status.code(), Status::Code::kInvalidArgument);
  EXPECT_EQ(status.message(), "unknown fruit 'Pear' (apple, pear, plum)");
  EXPECT_EQ(fruit, Fruit::kPear);
}

TEST(EnumNamesTest, ValueOutsideTheTableHasTheFallbackName) {
  const Fruit outside = static_cast<Fruit>(7);
  EXPECT_STREQ(EnumNameOf(outside, kFruitNames), "unknown");
  EXPECT_STREQ(EnumNameOf(outside, kFruitNames, "?"), "?");
}

}  // namespace
}  // namespace cairn::internal
