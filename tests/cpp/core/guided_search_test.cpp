// guided_upper_bound against std::upper_bound on CDF-like arrays (ties = empty intervals, mass
// concentrated in a few entries as a sun makes it, uniform), at every stored value and its
// neighbours, at the guide's bucket edges, at random keys, outside [0, 1) and for NaN.
#include "envmap/core/guided_search.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <random>
#include <vector>

namespace envmap {
namespace {

std::vector<float> cdf_of(std::vector<double> weights) {
  double sum = 0.0;
  for (double w : weights) sum += w;
  std::vector<float> cdf;
  double running = 0.0;
  for (double w : weights) cdf.push_back(float((running += w) / sum));
  cdf.back() = 1.0f;
  return cdf;
}

TEST(GuidedUpperBound, EqualsStdUpperBound) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> uniform(0.0, 1.0);
  std::vector<std::vector<float>> cdfs;
  for (std::size_t n : {1u, 2u, 3u, 7u, 64u, 100u, 1024u}) {
    std::vector<double> flat(n), ties(n), sun(n, 1e-6);
    for (std::size_t k = 0; k < n; ++k) {
      flat[k] = uniform(rng);
      ties[k] = k % 3 == 1 ? 0.0 : uniform(rng);
    }
    sun[n / 2] = 1e6;
    for (const auto& w : {flat, ties, sun}) cdfs.push_back(cdf_of(w));
  }
  for (const std::vector<float>& cdf : cdfs) {
    std::uint32_t guide[kGuideBuckets + 1];
    build_guide(cdf.data(), cdf.size(), guide);
    std::vector<float> keys = {-1.0f, -0.0f, 0.0f, 1.0f, 2.0f, std::nextafter(1.0f, 0.0f),
                               std::numeric_limits<float>::quiet_NaN(), std::numeric_limits<float>::infinity()};
    for (float v : cdf) keys.insert(keys.end(), {v, std::nextafter(v, 2.0f), std::nextafter(v, -1.0f)});
    for (int g = 0; g <= kGuideBuckets; ++g) {
      const float edge = float(g) / float(kGuideBuckets);
      keys.insert(keys.end(), {edge, std::nextafter(edge, 2.0f), std::nextafter(edge, -1.0f)});
    }
    for (int k = 0; k < 2000; ++k) keys.push_back(float(uniform(rng)));
    for (float key : keys) {
      const auto expected = std::size_t(std::upper_bound(cdf.begin(), cdf.end(), key) - cdf.begin());
      ASSERT_EQ(guided_upper_bound(cdf.data(), cdf.size(), guide, key), expected)
          << "n " << cdf.size() << " key " << key;
    }
  }
}

// The branch-free search on its own: every length 0..40 of sorted arrays with ties, keys at and
// between every value and beyond both ends.
TEST(GuidedUpperBound, BranchlessSearchEqualsStdUpperBound) {
  std::mt19937 rng(5);
  std::uniform_int_distribution<int> level(0, 9);
  for (std::size_t n = 0; n <= 40; ++n) {
    for (int trial = 0; trial < 20; ++trial) {
      std::vector<float> values(n);
      for (float& v : values) v = float(level(rng)) / 9.0f;  // many ties
      std::sort(values.begin(), values.end());
      std::vector<float> keys = {-1.0f, 2.0f};
      for (int k = 0; k <= 9; ++k) {
        const float v = float(k) / 9.0f;
        keys.insert(keys.end(), {v, std::nextafter(v, 2.0f), std::nextafter(v, -1.0f)});
      }
      for (float key : keys) {
        const auto expected = std::size_t(std::upper_bound(values.begin(), values.end(), key) - values.begin());
        ASSERT_EQ(branchless_upper_bound(values.data(), n, key), expected) << "n " << n << " key " << key;
      }
    }
  }
}

}  // namespace
}  // namespace envmap
