// The enum name tables behind the Parse...() / ...Name() pairs: lookup both ways, the message
// listing the names in table order, the output untouched on failure; the pair the macro defines.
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

// The pair CAIRN_ENUM_NAME_FUNCTIONS defines behaves as the table's lookups.
CAIRN_ENUM_NAME_FUNCTIONS(Fruit, kFruitNames, "fruit", ParseFruit, FruitName)

TEST(EnumNamesTest, DefinedPairParsesAndNamesThroughTheTable) {
  Fruit fruit = Fruit::kApple;
  ASSERT_TRUE(ParseFruit("plum", &fruit).ok());
  EXPECT_EQ(fruit, Fruit::kPlum);
  EXPECT_STREQ(FruitName(Fruit::kPear), "pear");
  EXPECT_STREQ(FruitName(static_cast<Fruit>(7)), "unknown");
  const Status status = ParseFruit("fig", &fruit);
  EXPECT_EQ(status.message(), "unknown fruit 'fig' (apple, pear, plum)");
  EXPECT_EQ(fruit, Fruit::kPlum);
}

}  // namespace
}  // namespace cairn::internal
