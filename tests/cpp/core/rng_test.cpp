// The counter-based generator: uniform (chi-square), decorrelated across keys, and a pure
// function of its key.
#include "envmap/core/rng.h"

#include <gtest/gtest.h>

#include <array>
#include <cstddef>
#include <cstdint>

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
