#include "envmap/core/name_table.h"

#include <gtest/gtest.h>

#include <string>
#include <vector>

namespace envmap {
namespace {

enum class Fruit { Apple, Banana, Cherry };
constexpr NameTable<Fruit, 3> kFruits{"fruit", {{{"apple", Fruit::Apple}, {"banana", Fruit::Banana}, {"cherry", Fruit::Cherry}}}};

TEST(NameTableTest, ParsesAndNamesEveryEntryBothWays) {
  for (const auto& [name, value] : kFruits.entries()) {
    EXPECT_EQ(kFruits.parse(name), value);
    EXPECT_STREQ(kFruits.name(value), name);
    EXPECT_TRUE(kFruits.contains(name));
  }
  EXPECT_EQ(kFruits.names(), (std::vector<std::string>{"apple", "banana", "cherry"}));
}

TEST(NameTableTest, UnknownNameMessageSuggestsTheNearestAndListsAll) {
  try {
    kFruits.parse("banan");
    FAIL() << "no exception";
  } catch (const InvalidArgument& e) {
    EXPECT_STREQ(e.what(),
                 "unknown fruit \"banan\" (did you mean \"banana\"?); expected one of \"apple\", \"banana\", \"cherry\"");
  }
  try {
    kFruits.parse("zzzzzz");
    FAIL() << "no exception";
  } catch (const InvalidArgument& e) {
    EXPECT_STREQ(e.what(), "unknown fruit \"zzzzzz\"; expected one of \"apple\", \"banana\", \"cherry\"");
  }
}

TEST(NameTableTest, NearestNameAllowsAThirdOfTheLongerNameEdited) {
  const std::vector<std::string> valid{"bilinear", "nearest", "box"};
  EXPECT_EQ(nearest_name("bilnear", valid), "bilinear");  // 1 edit of 8
  EXPECT_EQ(nearest_name("blinar", valid), "bilinear");   // 2 edits of 8
  EXPECT_EQ(nearest_name("bx", valid), "box");            // 1 edit, the minimum allowed
  EXPECT_EQ(nearest_name("foo", valid), "");              // 2 edits of 3
  EXPECT_EQ(nearest_name("anything", {}), "");
}

TEST(NameTableTest, NamingAValueOutsideTheTableIsAnError) {
  EXPECT_THROW(kFruits.name(Fruit(7)), Error);
}

}  // namespace
}  // namespace envmap
