#pragma once
/// A cube map's mip pyramid laid out for reads without branches: the GGX prefilter's reader
/// (prefilter.cpp reads ~10^8 bilinear taps per prefilter). Every face of every level is stored
/// with a one-texel border holding sampling.h's seam texels (CubeLevel::texel for i, j in
/// [-1, n]: the neighbouring face's edge texel, corners the mean of the three), and every texel
/// as 4 floats (channels beyond the map's are 0), so a bilinear read is four 16-byte loads at
/// an index computed without a test on edges. The arithmetic is CubeLevel::bilinear's, so the
/// values are its bits.

#include <cstddef>
#include <vector>

#include "envmap/environment/cube_map.h"

namespace envmap {

/// Where a bilinear read at (s, t) in [0, 1]^2 of `face` of a padded level of n texels per edge
/// finds its 2 x 2 texels: `index` of the top-left one (in texels from the level's start; the
/// others are index + 1, index + n + 2, index + n + 3) and the weights fx, fy.
struct PaddedTap {
  int index;
  float fx, fy;
};

/// floor(x) for x >= -1 (a truncation and a fix-up: plain operations a loop vectorises without
/// SSE4.1's rounding instruction), as an int and as a float; the float is exactly std::floor(x).
inline void floor_parts(float x, int& i, float& f) {
  i = int(x);
  f = float(i);
  const bool above = f > x;
  i -= above ? 1 : 0;
  f -= above ? 1.0f : 0.0f;
}

inline PaddedTap padded_tap(int n, int face, float s, float t) {
  const float xf = s * float(n) - 0.5f, yf = t * float(n) - 0.5f;
  int i, j;
  float x0, y0;
  floor_parts(xf, i, x0);
  floor_parts(yf, j, y0);
  const int stride = n + 2;
  return {(face * stride + j + 1) * stride + i + 1, xf - x0, yf - y0};
}

class PaddedCube {
 public:
  /// Copies the levels of `map` (its mip pyramid is built first) with their borders.
  explicit PaddedCube(const CubeMap& map);

  int levels() const { return int(m_sizes.size()); }
  /// Texels per face edge of level l (without the border).
  int size(int l) const { return m_sizes[std::size_t(l)]; }
  /// Index of level l's first texel in texels() (in texels, 4 floats each).
  int offset(int l) const { return m_offsets[std::size_t(l)]; }
  /// All levels, 4 floats per texel.
  const float* texels() const { return m_texels.data(); }

  /// Bilinear read of level l (out: 4 floats); equals CubeLevel::bilinear's channels.
  void bilinear(int level, int face, float s, float t, float* out) const;

 private:
  std::vector<int> m_sizes, m_offsets;
  std::vector<float> m_texels;
};

}  // namespace envmap
