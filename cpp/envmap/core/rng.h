#pragma once
/// Counter-based random numbers: a sample is a pure function of its key (seed, pixel, sample,
/// bounce, dimension), so a render draws the same numbers whatever the thread count or the
/// order tiles run in, and needs no generator state per thread.
///
/// The key's words are folded through the SplitMix64 finaliser (Steele, Lea & Flood 2014: the
/// output function of Java's SplittableRandom), one word at a time; the top 24 bits of the
/// result make a float in [0, 1) with every value a multiple of 2^-24.

#include <cstdint>

namespace envmap {

/// SplitMix64's finaliser: a bijection of 64-bit words whose every output bit depends on every
/// input bit.
constexpr std::uint64_t mix64(std::uint64_t z) {
  z += 0x9e3779b97f4a7c15ull;
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
  return z ^ (z >> 31);
}

/// Where a random number is used: which render (seed), which pixel and sample, and which use
/// along the path (bounce, and a dimension for several numbers at one bounce).
struct SampleKey {
  std::uint32_t seed = 0;
  std::uint32_t pixel = 0;   ///< y * width + x
  std::uint32_t sample = 0;  ///< the sample index within the pixel
};

/// A uniform float in [0, 1) for `key` at `bounce` and `dimension`.
constexpr float uniform_float(const SampleKey& key, std::uint32_t bounce, std::uint32_t dimension = 0) {
  std::uint64_t h = mix64(key.seed);
  h = mix64(h ^ key.pixel);
  h = mix64(h ^ (std::uint64_t(key.sample) << 32 | bounce));
  h = mix64(h ^ dimension);
  return float(h >> 40) * (1.0f / 16777216.0f);
}

}  // namespace envmap
