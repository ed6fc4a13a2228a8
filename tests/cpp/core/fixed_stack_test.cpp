// FixedStack: last in, first out, values copied exactly, and storage reusable after pops.
#include "envmap/core/fixed_stack.h"

#include <gtest/gtest.h>

namespace envmap {
namespace {

struct Item {
  float a = -1.0f;  // member initialisers, as the ray tracer's frames have
  int b = -1;
};

TEST(FixedStack, PopsInReverseOrderOfPushes) {
  FixedStack<Item, 4> stack;
  EXPECT_TRUE(stack.empty());
  for (int k = 0; k < 4; ++k) stack.push(Item{float(k) + 0.5f, 10 * k});
  EXPECT_EQ(stack.size(), 4u);
  for (int k = 3; k >= 0; --k) {
    Item item;
    stack.pop(item);
    EXPECT_EQ(item.a, float(k) + 0.5f);
    EXPECT_EQ(item.b, 10 * k);
  }
  EXPECT_TRUE(stack.empty());
}

TEST(FixedStack, InterleavedPushAndPopReuseSlots) {
  FixedStack<Item, 2> stack;
  stack.push(Item{1.0f, 1});
  stack.push(Item{2.0f, 2});
  Item item;
  stack.pop(item);
  EXPECT_EQ(item.b, 2);
  stack.push(Item{3.0f, 3});  // overwrites the popped slot
  stack.pop(item);
  EXPECT_EQ(item.b, 3);
  stack.pop(item);
  EXPECT_EQ(item.b, 1);
  EXPECT_TRUE(stack.empty());
}

}  // namespace
}  // namespace envmap
