// find_non_finite: its fast all-finite pass on the bits must agree with std::isfinite on every
// kind of float (the extremes of the finite range included) and at every position.
#include "envmap/image/finite.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstddef>
#include <limits>
#include <vector>

namespace envmap {
namespace {

TEST(FindNonFinite, ExtremeFiniteValuesAreFinite) {
  using L = std::numeric_limits<float>;
  const std::vector<float> values = {0.0f,         -0.0f,        L::max(),        -L::max(), L::min(),
                                     L::denorm_min(), -L::denorm_min(), L::epsilon(), 1.0f, -3.5e30f};
  EXPECT_EQ(find_non_finite(values.data(), values.size()).count(), 0u);
}

TEST(FindNonFinite, CountsAndLocatesEachKindAtEveryPosition) {
  using L = std::numeric_limits<float>;
  const float bad[] = {L::infinity(), -L::infinity(), L::quiet_NaN(), -L::quiet_NaN(), L::signaling_NaN()};
  for (const std::size_t size : {1u, 7u, 33u, 1000u}) {
    for (std::size_t at = 0; at < size; at += (size > 40 ? 97 : 1)) {
      for (const float b : bad) {
        std::vector<float> values(size, 1.0f);
        values[at] = b;
        if (at + 1 < size) values[size - 1] = L::infinity();  // a second one, at the end
        const NonFinite found = find_non_finite(values.data(), values.size());
        std::size_t nan = 0, inf = 0;
        for (const float v : values) (std::isnan(v) ? nan : inf) += std::isfinite(v) ? 0 : 1;
        EXPECT_EQ(found.nan, nan) << size << " " << at;
        EXPECT_EQ(found.inf, inf) << size << " " << at;
        EXPECT_EQ(found.first, at);
      }
    }
  }
}

// Buffers longer than a chunk (2^18 floats) are checked in parallel chunks: a single bad value in
// any chunk, at a chunk's first or last float, must still be found.
TEST(FindNonFinite, FindsOneValueInAnyChunkOfALongBuffer) {
  constexpr std::size_t kChunk = std::size_t(1) << 18;
  const std::size_t size = 5 * kChunk + 123;
  std::vector<float> values(size, 2.0f);
  EXPECT_EQ(find_non_finite(values.data(), size).count(), 0u);
  for (const std::size_t at : {std::size_t(0), kChunk - 1, kChunk, 3 * kChunk + 17, 5 * kChunk, size - 1}) {
    values[at] = std::numeric_limits<float>::quiet_NaN();
    const NonFinite found = find_non_finite(values.data(), size);
    EXPECT_EQ(found.nan, 1u) << at;
    EXPECT_EQ(found.first, at);
    values[at] = 2.0f;
  }
}

}  // namespace
}  // namespace envmap
