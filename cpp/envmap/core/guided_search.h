#pragma once
/// std::upper_bound over a sorted array of values in [0, 1] (a CDF), started from a guide table
/// (Chen and Asau's "indexed search"): guide[g] is the answer for the key g / kGuideBuckets, so a
/// key in [g / G, (g + 1) / G) has its answer between guide[g] and guide[g + 1] and the search
/// reads a few neighbouring values instead of ~log2(n) scattered ones, each a cache miss when
/// the array is one of many (a lat-long map's rows). The answer is std::upper_bound's for every
/// key: G is a power of two, so g / G and key * G are exact (tests/cpp/core/guided_search_test.cpp).

#include <algorithm>
#include <cstddef>
#include <cstdint>

namespace envmap {

constexpr int kGuideBuckets = 64;  // a power of two (exact bucket edges)

/// Fills guide[0 .. kGuideBuckets] for values[0 .. count) (sorted ascending).
inline void build_guide(const float* values, std::size_t count, std::uint32_t* guide) {
  for (int g = 0; g <= kGuideBuckets; ++g) {
    const float edge = float(g) / float(kGuideBuckets);
    guide[g] = std::uint32_t(std::upper_bound(values, values + count, edge) - values);
  }
}

/// std::upper_bound(first, first + count, key) - first for a key that is not NaN, without
/// branches on the values (Khuong and Morin's layout-free form: the halving step is a
/// conditional move), so a search at random keys does not mispredict once per level.
inline std::size_t branchless_upper_bound(const float* first, std::size_t count, float key) {
  if (count == 0) return 0;
  const float* base = first;
  // The answer stays in [base, base + count]: past base[half] if base[half] <= key.
  while (count > 1) {
    const std::size_t half = count / 2;
    base = base[half] <= key ? base + half : base;
    count -= half;
  }
  return std::size_t(base - first) + (*base <= key ? 1 : 0);
}

/// The guide bucket of `key`: g with g / kGuideBuckets <= key < (g + 1) / kGuideBuckets, or -1
/// for a key outside [0, 1) (NaN too), which the guide does not cover.
inline int guide_bucket(float key) {
  return key >= 0.0f && key < 1.0f ? int(key * float(kGuideBuckets)) : -1;
}

/// std::upper_bound(values, values + count, key) - values, through `guide` (build_guide's).
inline std::size_t guided_upper_bound(const float* values, std::size_t count, const std::uint32_t* guide,
                                      float key) {
  const int g = guide_bucket(key);
  if (g < 0)  // outside the guided range: the full search
    return std::size_t(std::upper_bound(values, values + count, key) - values);
  return guide[g] + branchless_upper_bound(values + guide[g], guide[g + 1] - guide[g], key);
}

}  // namespace envmap
