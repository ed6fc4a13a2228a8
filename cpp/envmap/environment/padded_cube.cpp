#include "envmap/environment/padded_cube.h"

#include <cstddef>

#include "envmap/environment/sampling.h"

namespace envmap {

PaddedCube::PaddedCube(const CubeMap& map) {
  map.build_mip_levels();
  const int channels = map.channels();
  std::size_t total = 0;
  for (int l = 0; l < map.mip_levels(); ++l) {
    const int n = map.level(l).size();
    m_sizes.push_back(n);
    m_offsets.push_back(int(total));
    total += 6 * std::size_t(n + 2) * std::size_t(n + 2);
  }
  m_texels.assign(total * 4, 0.0f);
  for (int l = 0; l < map.mip_levels(); ++l) {
    const CubeLevel& level = map.level(l);
    const int n = level.size();
    float* out = m_texels.data() + std::size_t(offset(l)) * 4;
    for (int face = 0; face < 6; ++face) {
      for (int j = -1; j <= n; ++j) {
        for (int i = -1; i <= n; ++i, out += 4) {
          const float* p = level.texel(face, i, j);
          for (int c = 0; c < channels; ++c) out[c] = p[c];
        }
      }
    }
  }
}

void PaddedCube::bilinear(int level, int face, float s, float t, float* out) const {
  const int n = size(level);
  const PaddedTap tap = padded_tap(n, face, s, t);
  const std::size_t row = std::size_t(n + 2) * 4;
  const float* p00 = texels() + (std::size_t(offset(level)) + std::size_t(tap.index)) * 4;
  const float *p10 = p00 + 4, *p01 = p00 + row, *p11 = p01 + 4;
  for (int k = 0; k < 4; ++k) {
    const float top = p00[k] + tap.fx * (p10[k] - p00[k]);
    const float bottom = p01[k] + tap.fx * (p11[k] - p01[k]);
    out[k] = top + tap.fy * (bottom - top);
  }
}

}  // namespace envmap
