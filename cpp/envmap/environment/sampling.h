#pragma once
/// Texel filtering shared by the maps: nearest and bilinear reads of flat images (lat-long:
/// u wraps, v clamps; sphere map: both clamp), seamless bilinear reads of cube faces, mip
/// pyramids, and trilinear blending between levels.
///
/// MIP PYRAMIDS (Williams 1983): level l of a W x H image is max(1, W >> l) x max(1, H >> l),
/// 1 + floor(log2(max(W, H))) levels; each level is made from the one above by a box filter:
/// every target texel is the exact area average of the source texels it covers, i.e. the
/// 2 x 2 average for even sizes; for an odd size 2m + 1 -> m each target texel averages an
/// interval (2m + 1)/m texels wide, partial texels weighted by their overlap (no texel is
/// dropped and the weights sum to 1, so a constant map stays constant at every level).
/// Lat-long levels are filtered in texel space (as every GPU does), the rows at the poles
/// clamped; cube faces are filtered per face.
///
/// TRILINEAR: level lod in [0, levels - 1] (clamped); l = floor(lod), the two levels l and l + 1
/// are read bilinearly and blended by lod - l. From a cone of apex angle c (radians) the level
/// is lod = log2(c / a), a the texel angle of level 0 at the looked-up texel (mapping.h).
///
/// CUBE SEAMS: a bilinear read needs the 2 x 2 texels around (s N - 0.5, t N - 0.5). A texel
/// beyond one edge of a face is replaced by the neighbouring face's texel that contains the
/// direction of the extrapolated texel centre (for texel i = N: s = (N + 0.5)/N); that is the
/// neighbour's edge texel at the same position along the shared edge, so both faces blend the
/// same four texels on the edge and filtering is continuous across it. A texel beyond two
/// edges (diagonal at a cube corner, where only three texels meet) is the mean of those three
/// texels, the same from all three faces. These borders are built once per level.

#include <array>
#include <atomic>
#include <cmath>
#include <cstddef>
#include <mutex>
#include <type_traits>
#include <utility>
#include <vector>

#include "envmap/core/prefetch.h"
#include "envmap/environment/fast_latlong.h"
#include "envmap/image/image.h"

namespace envmap {

/// 1 + floor(log2(max(width, height))).
int mip_level_count(int width, int height);

/// `src` box-filtered to width x height (each no larger than src's): every target texel is the
/// area average of the source texels it covers.
Image box_downsample(const Image& src, int width, int height);

/// Levels 1..mip_level_count-1 of `level0` (level 0 itself is not copied).
std::vector<Image> build_mip_chain(const Image& level0);

/// out[c] = a[c] + w (b[c] - a[c]) for c < channels.
inline void lerp_into(float* out, const float* a, const float* b, float w, int channels) {
  for (int c = 0; c < channels; ++c) out[c] = a[c] + w * (b[c] - a[c]);
}

/// Calls f(std::integral_constant<int, C>()) for C = channels (1..4), so that per-texel loops
/// over channels are unrolled at compile time.
template <typename F>
inline void with_channels(int channels, F&& f) {
  switch (channels) {
    case 1:
      f(std::integral_constant<int, 1>());
      break;
    case 2:
      f(std::integral_constant<int, 2>());
      break;
    case 3:
      f(std::integral_constant<int, 3>());
      break;
    default:
      f(std::integral_constant<int, 4>());
      break;
  }
}

/// One level of a flat image pyramid.
struct FlatLevel {
  const float* data = nullptr;
  int width = 0, height = 0;
};

/// Nearest texel of a level at continuous texel coordinates (x, y) (texel (i, j) covers
/// [i, i + 1) x [j, j + 1)); x wraps if WrapX, else clamps; y clamps.
template <int C, bool WrapX>
inline void nearest_flat(const FlatLevel& img, float x, float y, float* out) {
  const int w = img.width, h = img.height;
  int i = int(std::floor(x)), j = int(std::floor(y));
  if (WrapX) {
    i = i < 0 ? i + w : (i >= w ? i - w : i);
    i = i < 0 ? 0 : (i >= w ? w - 1 : i);  // |x| beyond one period cannot happen for u in [0, 1]
  } else {
    i = i < 0 ? 0 : (i >= w ? w - 1 : i);
  }
  j = j < 0 ? 0 : (j >= h ? h - 1 : j);
  const float* p = img.data + (std::size_t(j) * std::size_t(w) + std::size_t(i)) * C;
  for (int c = 0; c < C; ++c) out[c] = p[c];
}

/// The 2 x 2 texels and the weights of a bilinear read of a level (bilinear_flat).
struct BilinearTaps {
  const float *p00, *p10, *p01, *p11;  ///< (x0, y0), (x1, y0), (x0, y1), (x1, y1)
  float fx, fy;                        ///< weights of x1 and of y1
};

/// The taps of a bilinear read at continuous texel coordinates (x, y) (texel centres at
/// integer + 0.5); x wraps if WrapX, else clamps; y clamps.
template <int C, bool WrapX>
inline BilinearTaps bilinear_taps(const FlatLevel& img, float x, float y) {
  const int w = img.width, h = img.height;
  const float xf = x - 0.5f, yf = y - 0.5f;
  const float x0f = std::floor(xf), y0f = std::floor(yf);
  int i0 = int(x0f), i1 = i0 + 1, j0 = int(y0f), j1 = j0 + 1;
  if (WrapX) {  // x in [-0.5, w + 0.5] for u in [0, 1]: one wrap at most; clamp guards the rest
    i0 = i0 < 0 ? i0 + w : (i0 >= w ? i0 - w : i0);
    i1 = i1 < 0 ? i1 + w : (i1 >= w ? i1 - w : i1);
  }
  i0 = i0 < 0 ? 0 : (i0 >= w ? w - 1 : i0);
  i1 = i1 < 0 ? 0 : (i1 >= w ? w - 1 : i1);
  j0 = j0 < 0 ? 0 : (j0 >= h ? h - 1 : j0);
  j1 = j1 < 0 ? 0 : (j1 >= h ? h - 1 : j1);
  const std::size_t row0 = std::size_t(j0) * std::size_t(w), row1 = std::size_t(j1) * std::size_t(w);
  return {img.data + (row0 + std::size_t(i0)) * C, img.data + (row0 + std::size_t(i1)) * C,
          img.data + (row1 + std::size_t(i0)) * C, img.data + (row1 + std::size_t(i1)) * C,
          xf - x0f, yf - y0f};
}

/// The bilinear blend of C channels of taps into out.
template <int C>
inline void blend_taps(const BilinearTaps& t, float* out) {
  float result[C];  // a local result: out may not alias the texels, so no runtime alias checks
  for (int k = 0; k < C; ++k) {
    const float top = t.p00[k] + t.fx * (t.p10[k] - t.p00[k]);
    const float bottom = t.p01[k] + t.fx * (t.p11[k] - t.p01[k]);
    result[k] = top + t.fy * (bottom - top);
  }
  for (int k = 0; k < C; ++k) out[k] = result[k];
}

/// Bilinear read at continuous texel coordinates (x, y) (texel centres at integer + 0.5).
template <int C, bool WrapX>
inline void bilinear_flat(const FlatLevel& img, float x, float y, float* out) {
  blend_taps<C>(bilinear_taps<C, WrapX>(img, x, y), out);
}

/// Asks the caches for the four texels of taps (their first and last floats: a texel may
/// straddle a cache line). A batch requests its texels some lookups before it reads them, so
/// the cache misses overlap instead of coming one after the other (lookups along a cube face's
/// rows or at random directions are bound by them). Changes no value.
template <int C>
inline void prefetch_taps(const BilinearTaps& t) {
  prefetch_address(t.p00);
  prefetch_address(t.p10 + (C - 1));
  prefetch_address(t.p01);
  prefetch_address(t.p11 + (C - 1));
}

/// The mip pyramid of a flat image (lat-long, sphere map): level 0 is the image itself (not
/// copied; it must outlive the pyramid), levels 1.. are built on first use, once, thread-safely.
class FlatPyramid {
 public:
  explicit FlatPyramid(const Image& level0);
  FlatPyramid(const FlatPyramid&) = delete;
  FlatPyramid& operator=(const FlatPyramid&) = delete;

  int levels() const { return m_levels; }
  /// Level l, clamped to [0, levels() - 1].
  const FlatLevel& level(int l) const {
    if (l <= 0) return m_view[0];
    if (!m_built.load(std::memory_order_acquire)) build();  // std::call_once costs a TLS access
    return m_view[std::size_t(l < m_levels ? l : m_levels - 1)];
  }
  const Image& image(int l) const;

 private:
  void build() const;

  const Image& m_level0;
  int m_levels;
  mutable std::once_flag m_once;
  mutable std::atomic<bool> m_built{false};
  mutable std::vector<Image> m_mips;
  mutable std::array<FlatLevel, 32> m_view{};
};

/// A flat image and its pyramid: what the flat maps (lat-long, flat_map.h's projections) hold
/// through a shared_ptr, so every transformed view of a map shares the texels and their mips.
struct FlatTexels {
  explicit FlatTexels(Image level0) : image(std::move(level0)) {}
  Image image;
  FlatPyramid pyramid{image};
};

/// One mip level of a cube map: six n x n faces (face-major, rows top-down, interleaved
/// channels) plus the seam borders described at the top of this file.
class CubeLevel {
 public:
  /// Builds the borders of the faces at `texels` (6 n n channels floats, which must outlive
  /// this level unless `owned` holds them).
  CubeLevel(const float* texels, int n, int channels, std::vector<float> owned = {});
  CubeLevel(const CubeLevel&) = delete;
  CubeLevel& operator=(const CubeLevel&) = delete;

  int size() const { return m_n; }
  const float* texels() const { return m_texels; }

  /// Texel (i, j) of `face` for i, j in [-1, n]: beyond an edge, the seam border.
  const float* texel(int face, int i, int j) const {
    const bool in_i = unsigned(i) < unsigned(m_n), in_j = unsigned(j) < unsigned(m_n);
    const std::size_t c = std::size_t(m_channels), n = std::size_t(m_n), f = std::size_t(face);
    if (in_i && in_j) return m_texels + ((f * n + std::size_t(j)) * n + std::size_t(i)) * c;
    if (in_j) return m_edges.data() + ((f * 4 + (i < 0 ? 0 : 1)) * n + std::size_t(j)) * c;
    if (in_i) return m_edges.data() + ((f * 4 + (j < 0 ? 2 : 3)) * n + std::size_t(i)) * c;
    return m_corners.data() + (f * 4 + (i < 0 ? 0 : 1) + (j < 0 ? 0 : 2)) * c;
  }

  /// Nearest texel at (s, t) of `face`.
  template <int C>
  void nearest(int face, float s, float t, float* out) const {
    int i = int(s * float(m_n)), j = int(t * float(m_n));
    i = i < 0 ? 0 : (i >= m_n ? m_n - 1 : i);
    j = j < 0 ? 0 : (j >= m_n ? m_n - 1 : j);
    const float* p = texel(face, i, j);
    for (int c = 0; c < C; ++c) out[c] = p[c];
  }

  /// Seamless bilinear read at (s, t) in [0, 1]^2 of `face`.
  template <int C>
  void bilinear(int face, float s, float t, float* out) const {
    const float xf = s * float(m_n) - 0.5f, yf = t * float(m_n) - 0.5f;
    const float x0f = std::floor(xf), y0f = std::floor(yf);
    const float fx = xf - x0f, fy = yf - y0f;
    const int i0 = int(x0f), j0 = int(y0f);
    const float *p00, *p10, *p01, *p11;
    if (i0 >= 0 && j0 >= 0 && i0 + 1 < m_n && j0 + 1 < m_n) {  // interior: no border lookups
      const std::size_t c = std::size_t(C), n = std::size_t(m_n);
      p00 = m_texels + ((std::size_t(face) * n + std::size_t(j0)) * n + std::size_t(i0)) * c;
      p10 = p00 + c;
      p01 = p00 + n * c;
      p11 = p01 + c;
    } else {
      p00 = texel(face, i0, j0);
      p10 = texel(face, i0 + 1, j0);
      p01 = texel(face, i0, j0 + 1);
      p11 = texel(face, i0 + 1, j0 + 1);
    }
    for (int k = 0; k < C; ++k) {
      const float top = p00[k] + fx * (p10[k] - p00[k]);
      const float bottom = p01[k] + fx * (p11[k] - p01[k]);
      out[k] = top + fy * (bottom - top);
    }
  }

 private:
  const float* m_texels;
  int m_n, m_channels;
  std::vector<float> m_owned, m_edges, m_corners;
};

/// Level l + 1 of a cube map from level l (each face box-filtered to max(1, n / 2)).
std::vector<float> cube_downsample(const float* texels, int n, int channels);

/// Mip level for a cone of apex angle `cone_angle` over texels of angle `texel_angle`,
/// clamped to [0, levels - 1] (0 for a zero, negative or NaN cone).
inline float lod_from_cone(float cone_angle, float texel_angle, int levels) {
  if (!(cone_angle > texel_angle)) return 0.0f;
  const float lod = std::log2(cone_angle / texel_angle);
  return lod < float(levels - 1) ? lod : float(levels - 1);
}

/// Trilinear blend of C channels: read(level, out) reads one level bilinearly; lod is clamped.
template <int C, typename Read>
inline void trilinear(float lod, int levels, const Read& read, float* out) {
  if (!(lod > 0.0f)) lod = 0.0f;
  if (lod >= float(levels - 1)) {
    read(levels - 1, out);
    return;
  }
  const int l = int(lod);
  const float w = lod - float(l);
  read(l, out);
  if (w > 0.0f) {
    float next[C];
    read(l + 1, next);
    for (int c = 0; c < C; ++c) out[c] += w * (next[c] - out[c]);
  }
}

/// Level index for a Nearest/Bilinear read at `lod`: floor, clamped to [0, levels - 1].
inline int level_of(float lod, int levels) {
  if (!(lod > 0.0f)) return 0;
  // Clamped before the conversion: int(lod) of a lod beyond INT_MAX is undefined.
  return lod < float(levels - 1) ? int(lod) : levels - 1;
}

/// True if d is finite and non-zero.
inline bool valid_direction(const Vec3& d) {
  return std::isfinite(d.x) && std::isfinite(d.y) && std::isfinite(d.z) &&
         (d.x != 0.0f || d.y != 0.0f || d.z != 0.0f);
}

}  // namespace envmap
