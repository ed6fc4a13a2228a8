#include "envmap/environment/latlong_batch.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>

#include "envmap/core/error.h"

namespace envmap {
namespace {

constexpr std::size_t kChunk = 256;
constexpr int kMaxLevels = 32;

// Where the 2 x 2 texels of a chunk's bilinear reads of one level are (bilinear_taps<C, true>'s
// arithmetic): texel indices within the level, the row step to the second row, the weights.
struct Addresses {
  std::uint32_t i00[kChunk], i10[kChunk], down[kChunk];
  float fx[kChunk], fy[kChunk];
};

// Level l of a pyramid is max(1, W >> l) x max(1, H >> l) (sampling.h): computed, not looked up in
// a table, because GCC vectorises variable shifts but not gathers of table entries.
struct LevelSizes {
  int width, height;  // level 0
};

// The addressing of reads [0, n) of the chunk at level[k] + add (clamped to the pyramid; lanes
// that read nothing get coordinates 0, so every conversion is of a finite value).
__attribute__((always_inline)) inline void address_chunk(const LevelSizes& sizes, int last, const float* u,
                                                         const float* v, const int* level, int add,
                                                         std::size_t n, Addresses& a) {
  for (std::size_t k = 0; k < n; ++k) {
    const int lk = level[k];
    const float uk = u[k], vk = v[k];  // loaded whatever the lane does: no branch in the loop
    const bool reads = lk >= 0;
    const int l = std::min(std::max(lk + add, 0), last);
    const int w = std::max(sizes.width >> l, 1), h = std::max(sizes.height >> l, 1);
    const float x = (reads ? uk : 0.0f) * float(w), y = (reads ? vk : 0.0f) * float(h);
    const float xf = x - 0.5f, yf = y - 0.5f;
    const float x0f = std::floor(xf), y0f = std::floor(yf);
    int i0 = int(x0f), i1 = i0 + 1, j0 = int(y0f), j1 = j0 + 1;
    // bilinear_taps' wrap (one period at most) and clamps, as sums and min / max: the nested
    // selects of its form are too much control flow for GCC to vectorise, these are not.
    i0 += (i0 < 0 ? w : 0) - (i0 >= w ? w : 0);
    i1 += (i1 < 0 ? w : 0) - (i1 >= w ? w : 0);
    i0 = std::min(std::max(i0, 0), w - 1);
    i1 = std::min(std::max(i1, 0), w - 1);
    j0 = std::min(std::max(j0, 0), h - 1);
    j1 = std::min(std::max(j1, 0), h - 1);
    const std::uint32_t row0 = std::uint32_t(j0) * std::uint32_t(w);
    a.i00[k] = row0 + std::uint32_t(i0);
    a.i10[k] = row0 + std::uint32_t(i1);
    a.down[k] = std::uint32_t(j1 - j0) * std::uint32_t(w);
    a.fx[k] = xf - x0f;
    a.fy[k] = yf - y0f;
  }
}

void address_baseline(const LevelSizes& sizes, int last, const float* u, const float* v, const int* level, int add,
                      std::size_t n, Addresses& a) {
  address_chunk(sizes, last, u, v, level, add, n, a);
}

ENVMAP_TARGET_AVX2 void address_avx2(const LevelSizes& sizes, int last, const float* u, const float* v,
                                     const int* level, int add, std::size_t n, Addresses& a) {
  address_chunk(sizes, last, u, v, level, add, n, a);
}

void address(SimdPath path, const LevelSizes& sizes, int last, const float* u, const float* v, const int* level,
             int add, std::size_t n, Addresses& a) {
  if (runs_avx2(path)) {
    address_avx2(sizes, last, u, v, level, add, n, a);
  } else {
    address_baseline(sizes, last, u, v, level, add, n, a);
  }
}

template <int C>
BilinearTaps taps_at(const float* data, const Addresses& a, std::size_t k) {
  const std::size_t i00 = a.i00[k], i10 = a.i10[k], down = a.down[k];
  return {data + i00 * C, data + i10 * C, data + (i00 + down) * C, data + (i10 + down) * C, a.fx[k], a.fy[k]};
}

template <int C>
void read_chunk(const FlatLevel* levels, const LevelSizes& sizes, int level_count, const LatLongReads& r,
                std::size_t n, float* out, SimdPath path) {
  Addresses first, second;
  address(path, sizes, level_count - 1, r.u, r.v, r.level, 0, n, first);
  int any_blend = 0;  // int masks without a short circuit: no branch per read
  for (std::size_t k = 0; k < n; ++k) any_blend |= int(r.level[k] >= 0) & int(r.blend[k] > 0.0f);
  const bool blends = any_blend != 0;
  if (blends) address(path, sizes, level_count - 1, r.u, r.v, r.level, 1, n, second);
  auto prefetch = [&](std::size_t k) {
    const int l = r.level[k];
    if (l < 0) return;
    prefetch_taps<C>(taps_at<C>(levels[l].data, first, k));
    if (r.blend[k] > 0.0f) prefetch_taps<C>(taps_at<C>(levels[l + 1].data, second, k));
  };
  // 64 reads ahead: the taps of a cube face's row wander over the lat-long map, out of the
  // hardware prefetcher's reach, and a 2048 x 1024 map to 512^2 faces took 7 % less than at 16.
  constexpr std::size_t kPrefetchAhead = 64;
  for (std::size_t k = 0; k < std::min(n, kPrefetchAhead); ++k) prefetch(k);
  for (std::size_t k = 0; k < n; ++k) {
    if (k + kPrefetchAhead < n) prefetch(k + kPrefetchAhead);
    float* o = out + k * std::size_t(C);
    const int l = r.level[k];
    if (l < 0) {
      std::fill(o, o + C, 0.0f);
      continue;
    }
    blend_taps<C>(taps_at<C>(levels[l].data, first, k), o);
    const float w = r.blend[k];
    if (w > 0.0f) {  // trilinear()'s blend with the next level
      float next[C];
      blend_taps<C>(taps_at<C>(levels[l + 1].data, second, k), next);
      for (int c = 0; c < C; ++c) o[c] += w * (next[c] - o[c]);
    }
  }
}

// plan_latlong_reads' loop: valid_direction(), level_of() and trilinear()'s split of the lod,
// written without branches (a NaN lod reads level 0 as `!(lod > 0)` does there; clamping before
// the conversion keeps every int conversion in range).
__attribute__((always_inline)) inline void plan_loop(const float* x, const float* y, const float* z,
                                                     const float* lod, std::size_t count, int levels,
                                                     bool trilinear, int* level, float* blend) {
  const float last = float(levels - 1), max = std::numeric_limits<float>::max();
  for (std::size_t k = 0; k < count; ++k) {
    const float dx = x[k], dy = y[k], dz = z[k], lk = lod[k];
    // Masks as int with bitwise & and |: a bool, or a short circuit, stops GCC vectorising the loop.
    const int finite = (std::abs(dx) <= max) & (std::abs(dy) <= max) & (std::abs(dz) <= max);
    const int valid = finite & ((dx != 0.0f) | (dy != 0.0f) | (dz != 0.0f));
    const float t = std::min(std::max(0.0f, lk), last);  // in [0, levels - 1]; NaN: 0
    const int l = int(t);
    // trilinear(): the last level alone. Weights are multiplied by 1 or 0 rather than selected:
    // GCC turns that select back into a branch (the same values: t - l is finite and >= 0).
    const int blends = int(trilinear) & (t < last) & valid;
    level[k] = valid ? l : -1;
    blend[k] = (t - float(l)) * float(blends);
  }
}

void plan_baseline(const float* x, const float* y, const float* z, const float* lod, std::size_t count, int levels,
                   bool trilinear, int* level, float* blend) {
  plan_loop(x, y, z, lod, count, levels, trilinear, level, blend);
}

ENVMAP_TARGET_AVX2 void plan_avx2(const float* x, const float* y, const float* z, const float* lod,
                                  std::size_t count, int levels, bool trilinear, int* level, float* blend) {
  plan_loop(x, y, z, lod, count, levels, trilinear, level, blend);
}

}  // namespace

void plan_latlong_reads(const float* x, const float* y, const float* z, const float* lod, std::size_t count,
                        int levels, bool trilinear, int* level, float* blend, SimdPath path) {
  float zeros[kChunk];
  if (!lod) {  // one loop for both: level 0 as lods of 0
    for (std::size_t begin = 0; begin < count; begin += kChunk) {
      const std::size_t n = std::min(kChunk, count - begin);
      std::fill(zeros, zeros + n, 0.0f);
      plan_latlong_reads(x + begin, y + begin, z + begin, zeros, n, levels, trilinear, level + begin, blend + begin,
                         path);
    }
    return;
  }
  if (runs_avx2(path)) {
    plan_avx2(x, y, z, lod, count, levels, trilinear, level, blend);
  } else {
    plan_baseline(x, y, z, lod, count, levels, trilinear, level, blend);
  }
}

void read_latlong_batch(const FlatLevel* levels, int level_count, int channels, const LatLongReads& reads,
                        std::size_t count, float* out, SimdPath path) {
  const LevelSizes sizes{levels[0].width, levels[0].height};
  const int used = std::min(level_count, kMaxLevels);
  for (int l = 0; l < used; ++l) {
    if (levels[l].width != std::max(1, sizes.width >> l) || levels[l].height != std::max(1, sizes.height >> l))
      throw Error(concat("read_latlong_batch: level ", l, " is ", levels[l].width, "x", levels[l].height,
                         ", not the pyramid's max(1, W >> l) x max(1, H >> l)"));
  }
  for (std::size_t begin = 0; begin < count; begin += kChunk) {
    const std::size_t n = std::min(kChunk, count - begin);
    const LatLongReads r{reads.u + begin, reads.v + begin, reads.level + begin, reads.blend + begin};
    float* o = out + begin * std::size_t(channels);
    with_channels(channels, [&](auto c) { read_chunk<decltype(c)::value>(levels, sizes, used, r, n, o, path); });
  }
}

}  // namespace envmap
