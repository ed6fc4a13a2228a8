#pragma once
/// Counter-based random numbers: a sample is a pure function of its key (seed, pixel, sample,
/// bounce, dimension), so a render draws the same numbers whatever the thread count or the
/// order tiles run in, and needs no generator state per thread.
///
/// The key's words are folded through the SplitMix64 finaliser (Steele, Lea & Flood 2014: the
/// output function of Java's SplittableRandom), one word at a time; the top 24 bits of the
/// result make a float in [0, 1) with every value a multiple of 2^-24.
///
/// sobol_pair() gives stratified 2D points over a pixel's samples: the first two dimensions of
/// the Sobol sequence (a (0, 2)-sequence: any 2^m consecutive points from index 0 put exactly
/// one point in every elementary interval of area 2^-m, e.g. each cell of a 2^(m/2) grid),
/// the sample index shuffled and each dimension Owen-scrambled by hashes of the key (Burley
/// 2020, "Practical Hash-based Owen Scrambling"), so every point is uniform on its own and
/// different pixels, bounces and pairs are decorrelated.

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

/// Laine and Karras' hash-based scramble of the bits of x, each bit flipped by a function of
/// the bits below it (applied to bit-reversed values it is a nested uniform scramble).
constexpr std::uint32_t laine_karras(std::uint32_t x, std::uint32_t seed) {
  x += seed;
  x ^= x * 0x6c50b47cu;
  x ^= x * 0xb82f1e52u;
  x ^= x * 0xc7afe638u;
  x ^= x * 0x8d22f6e6u;
  return x;
}

constexpr std::uint32_t reverse_bits(std::uint32_t x) {
  x = ((x >> 1) & 0x55555555u) | ((x & 0x55555555u) << 1);
  x = ((x >> 2) & 0x33333333u) | ((x & 0x33333333u) << 2);
  x = ((x >> 4) & 0x0f0f0f0fu) | ((x & 0x0f0f0f0fu) << 4);
  x = ((x >> 8) & 0x00ff00ffu) | ((x & 0x00ff00ffu) << 8);
  return (x >> 16) | (x << 16);
}

/// Owen scrambling of a 32-bit fixed-point coordinate.
constexpr std::uint32_t nested_uniform_scramble(std::uint32_t x, std::uint32_t seed) {
  return reverse_bits(laine_karras(reverse_bits(x), seed));
}

/// The second dimension of the Sobol sequence at `index`, bit-reversed: bit m is the XOR of the
/// bits k of index whose direction number v_k has bit 31 - m, i.e. (Pascal's matrix mod 2,
/// Lucas) of every k whose bits contain m's. That superset sum runs in five shift-and-XOR
/// steps, one per bit of m, instead of a loop over index's 32 bits.
constexpr std::uint32_t sobol_dimension1_reversed(std::uint32_t index) {
  std::uint32_t z = index;
  z ^= (z >> 1) & 0x55555555u;
  z ^= (z >> 2) & 0x33333333u;
  z ^= (z >> 4) & 0x0f0f0f0fu;
  z ^= (z >> 8) & 0x00ff00ffu;
  z ^= (z >> 16) & 0x0000ffffu;
  return z;
}

/// A stratified point (u1, u2) in [0, 1)^2 for `key`'s sample at `bounce`, pair `pair` (see the
/// top of the file). Over the samples 0 .. 2^m - 1 of one pixel the points are stratified.
inline void sobol_pair(const SampleKey& key, std::uint32_t bounce, std::uint32_t pair, float& u1, float& u2) {
  std::uint64_t h = mix64(key.seed);
  h = mix64(h ^ key.pixel);
  h = mix64(h ^ (std::uint64_t(bounce) << 32 | (0x80000000u | pair)));
  const std::uint32_t index = nested_uniform_scramble(key.sample, std::uint32_t(h));
  // Sobol dimension 0 is reverse_bits(index) and dimension 1 reverse_bits(sobol_dimension1_
  // reversed(index)); each is Owen-scrambled, nested_uniform_scramble(reverse_bits(r)) being
  // reverse_bits(laine_karras(r)).
  const std::uint64_t g = mix64(h);
  const std::uint32_t x = reverse_bits(laine_karras(index, std::uint32_t(g)));
  const std::uint32_t y = reverse_bits(laine_karras(sobol_dimension1_reversed(index), std::uint32_t(g >> 32)));
  u1 = float(x >> 8) * (1.0f / 16777216.0f);
  u2 = float(y >> 8) * (1.0f / 16777216.0f);
}

}  // namespace envmap
