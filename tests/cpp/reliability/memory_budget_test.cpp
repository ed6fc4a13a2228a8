// The memory budget: ENVMAP_MEMORY_BUDGET parsing, the default, and the message of a refusal.
#include "envmap/core/memory_budget.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdlib>
#include <string>
#include <utility>

#include "envmap/core/error.h"
#include "envmap/image/image.h"

namespace envmap {
namespace {

// Sets ENVMAP_MEMORY_BUDGET for one scope (unset when `value` is null), restoring it after.
class BudgetVariable {
 public:
  explicit BudgetVariable(const char* value) {
    if (const char* old = std::getenv("ENVMAP_MEMORY_BUDGET")) m_old = old, m_had = true;
    value ? setenv("ENVMAP_MEMORY_BUDGET", value, 1) : unsetenv("ENVMAP_MEMORY_BUDGET");
  }
  ~BudgetVariable() {
    m_had ? setenv("ENVMAP_MEMORY_BUDGET", m_old.c_str(), 1) : unsetenv("ENVMAP_MEMORY_BUDGET");
  }

 private:
  std::string m_old;
  bool m_had = false;
};

constexpr std::size_t kKiB = 1024, kMiB = kKiB * 1024, kGiB = kMiB * 1024;

TEST(MemoryBudget, ParsesSizesWithBinarySuffixes) {
  const std::pair<const char*, std::size_t> cases[] = {
      {"1000", 1000},     {"512k", 512 * kKiB}, {"512KiB", 512 * kKiB},
      {"3M", 3 * kMiB},   {"3 MB", 3 * kMiB},   {"1.5G", kGiB * 3 / 2},
      {"2GiB", 2 * kGiB}, {"1t", 1024 * kGiB},  {"0", 0},
      {"unlimited", 0},   {"None", 0},
  };
  for (const auto& [text, bytes] : cases) {
    BudgetVariable v(text);
    EXPECT_EQ(memory_budget(), bytes) << "ENVMAP_MEMORY_BUDGET=" << text;
  }
}

TEST(MemoryBudget, RefusesUnparsableValuesNamingTheVariable) {
  for (const char* text : {"lots", "12X", "-5G", "G", "1e999"}) {
    BudgetVariable v(text);
    try {
      memory_budget();
      ADD_FAILURE() << "accepted ENVMAP_MEMORY_BUDGET=" << text;
    } catch (const InvalidArgument& e) {
      EXPECT_NE(std::string(e.what()).find(std::string("ENVMAP_MEMORY_BUDGET='") + text + "'"),
                std::string::npos)
          << e.what();
    }
  }
}

TEST(MemoryBudget, DefaultsToHalfThePhysicalMemory) {
  BudgetVariable v(nullptr);
  const std::size_t physical = std::size_t(sysconf(_SC_PHYS_PAGES)) * std::size_t(sysconf(_SC_PAGE_SIZE));
  EXPECT_EQ(memory_budget(), physical / 2);
}

TEST(MemoryBudget, RefusalGivesBothFigures) {
  BudgetVariable v("12G");
  EXPECT_NO_THROW(check_allocation(12.0 * kGiB, "exactly the budget"));
  try {
    check_allocation(37.2 * kGiB, "a huge render");
    ADD_FAILURE() << "37.2 GiB passed a 12 GiB budget";
  } catch (const InvalidArgument& e) {
    EXPECT_STREQ(e.what(),
                 "a huge render would need 37.2 GiB, over the budget of 12.0 GiB (set ENVMAP_MEMORY_BUDGET)");
  }
}

TEST(MemoryBudget, ImageConstructorChecksBeforeAllocating) {
  BudgetVariable v("1M");
  EXPECT_NO_THROW(Image(256, 256, 4));  // exactly 1 MiB
  EXPECT_THROW(Image(257, 256, 4), InvalidArgument);
  // Far past any machine's memory: refused by the check, never reaching the allocator.
  BudgetVariable large("64G");
  EXPECT_THROW(Image(65536, 65536, 64), InvalidArgument);
}

TEST(MemoryBudget, FormatsBytes) {
  EXPECT_EQ(format_bytes(512), "512 B");
  EXPECT_EQ(format_bytes(1536), "1.5 KiB");
  EXPECT_EQ(format_bytes(6.0 * kMiB), "6.0 MiB");
  EXPECT_EQ(format_bytes(256.0 * kGiB), "256.0 GiB");
}

}  // namespace
}  // namespace envmap
