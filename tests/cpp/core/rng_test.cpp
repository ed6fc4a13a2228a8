// The counter-based generator: uniform (chi-square), decorrelated across keys, and a pure
// function of its key.
#include "envmap/core/rng.h"

#include <gtest/gtest.h>

#include <array>
#include <cstddef>
#include <cstdint>
#include <random>
#include <vector>

namespace envmap {
namespace {

// Chi-square of `n` draws over `B` equal bins; for B - 1 = 63 degrees of freedom the 99.9%
// quantile is 103.4 (tables), the mean 63.
template <typename Draw>
double chi_square(Draw draw, int n) {
  constexpr int B = 64;
  std::array<int, B> counts{};
  for (int k = 0; k < n; ++k) {
    const float u = draw(k);
    EXPECT_GE(u, 0.0f);
    EXPECT_LT(u, 1.0f);
    ++counts[std::size_t(u * B)];
  }
  const double expected = double(n) / B;
  double chi2 = 0.0;
  for (int c : counts) chi2 += (c - expected) * (c - expected) / expected;
  return chi2;
}

TEST(Rng, UniformAlongEveryCounter) {
  constexpr int n = 200000;
  const double chi2_limit = 103.4;
  EXPECT_LT(chi_square([](int k) { return uniform_float({0, std::uint32_t(k), 0}, 0); }, n), chi2_limit);
  EXPECT_LT(chi_square([](int k) { return uniform_float({0, 7, std::uint32_t(k)}, 0); }, n), chi2_limit);
  EXPECT_LT(chi_square([](int k) { return uniform_float({0, 7, 3}, std::uint32_t(k)); }, n), chi2_limit);
  EXPECT_LT(chi_square([](int k) { return uniform_float({std::uint32_t(k), 7, 3}, 1); }, n), chi2_limit);
}

TEST(Rng, NeighbouringKeysAreUncorrelated) {
  // Pairs (u(pixel k), u(pixel k + 1)) fill the unit square evenly: chi-square over 8 x 8 cells.
  constexpr int n = 200000;
  std::array<int, 64> counts{};
  for (int k = 0; k < n; ++k) {
    const float a = uniform_float({0, std::uint32_t(k), 0}, 0), b = uniform_float({0, std::uint32_t(k + 1), 0}, 0);
    ++counts[std::size_t(int(a * 8) * 8 + int(b * 8))];
  }
  double chi2 = 0.0;
  for (int c : counts) chi2 += (c - n / 64.0) * (c - n / 64.0) / (n / 64.0);
  EXPECT_LT(chi2, 103.4);
}

TEST(Rng, APureFunctionOfItsKey) {
  const SampleKey key{3, 12345, 17};
  EXPECT_EQ(uniform_float(key, 4, 1), uniform_float(key, 4, 1));
  EXPECT_NE(uniform_float(key, 4, 1), uniform_float(key, 4, 0));
  EXPECT_NE(uniform_float(key, 4, 1), uniform_float({4, 12345, 17}, 4, 1));
  static_assert(mix64(0) == 0xe220a8397b1dcdafull, "SplitMix64's first output from state 0");
}

}  // namespace
}  // namespace envmap

namespace envmap {
namespace {

// sobol_pair: 256 samples of one pixel put exactly one point in each cell of a 16 x 16 grid
// (and of the 256 x 1 and 1 x 256 grids: the (0, 2)-sequence's elementary intervals), for
// several pixels, bounces and pairs; and over many pixels every point is uniform (chi-square on
// an 8 x 8 grid, 63 degrees of freedom, 99.9% quantile 103.4).
TEST(Rng, SobolPairsAreStratifiedPerPixelAndUniformAcrossPixels) {
  for (std::uint32_t pixel : {0u, 17u, 40000u}) {
    for (std::uint32_t bounce : {0u, 3u}) {
      for (std::uint32_t pair : {0u, 1u}) {
        std::array<int, 256> square{}, rows{}, columns{};
        for (std::uint32_t k = 0; k < 256; ++k) {
          float u1 = 0.0f, u2 = 0.0f;
          sobol_pair({5, pixel, k}, bounce, pair, u1, u2);
          ASSERT_TRUE(u1 >= 0.0f && u1 < 1.0f && u2 >= 0.0f && u2 < 1.0f);
          ++square[std::size_t(int(u1 * 16) * 16 + int(u2 * 16))];
          ++columns[std::size_t(u1 * 256)];
          ++rows[std::size_t(u2 * 256)];
        }
        for (int c = 0; c < 256; ++c) {
          EXPECT_EQ(square[std::size_t(c)], 1) << pixel << " " << bounce << " " << pair;
          EXPECT_EQ(rows[std::size_t(c)], 1);
          EXPECT_EQ(columns[std::size_t(c)], 1);
        }
      }
    }
  }
  std::array<int, 64> counts{};
  constexpr int n = 100000;
  for (int p = 0; p < n; ++p) {
    float u1 = 0.0f, u2 = 0.0f;
    sobol_pair({1, std::uint32_t(p), 3}, 0, 0, u1, u2);
    ++counts[std::size_t(int(u1 * 8) * 8 + int(u2 * 8))];
  }
  double chi2 = 0.0;
  for (int c : counts) chi2 += (c - n / 64.0) * (c - n / 64.0) / (n / 64.0);
  EXPECT_LT(chi2, 103.4);
}

// The superset-sum form of Sobol's second dimension against its definition: the XOR of the
// direction numbers v_0 = 2^31, v_k = v_(k-1) ^ (v_(k-1) >> 1) of the index's set bits, and the
// first points of the unscrambled sequence, 0, 1/2, 3/4, 1/4, 5/8, 1/8, 3/8, 7/8.
TEST(Rng, SobolDimensionOneMatchesItsDirectionNumbers) {
  auto by_direction_numbers = [](std::uint32_t index) {
    std::uint32_t y = 0, v = 1u << 31;
    for (int k = 0; k < 32; ++k, v ^= v >> 1)
      if ((index >> k) & 1u) y ^= v;
    return y;
  };
  std::mt19937 rng(17);
  std::vector<std::uint32_t> indices = {0u, 1u, 2u, 3u, 0xffffffffu, 0x80000000u, 0x55555555u};
  for (int k = 0; k < 100000; ++k) indices.push_back(std::uint32_t(rng()));
  for (std::uint32_t index : indices)
    ASSERT_EQ(reverse_bits(sobol_dimension1_reversed(index)), by_direction_numbers(index)) << "index " << index;
  const double first[8] = {0.0, 0.5, 0.75, 0.25, 0.625, 0.125, 0.375, 0.875};
  for (std::uint32_t i = 0; i < 8; ++i)
    EXPECT_EQ(double(reverse_bits(sobol_dimension1_reversed(i))) / 4294967296.0, first[i]) << "index " << i;
}

}  // namespace
}  // namespace envmap
