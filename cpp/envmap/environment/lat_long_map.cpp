#include "envmap/environment/lat_long_map.h"

#include <algorithm>
#include <array>
#include <array>
#include <cstddef>
#include <cmath>
#include <memory>
#include <utility>

#include "envmap/core/error.h"
#include "envmap/image/finite.h"

namespace envmap {

LatLongMap::LatLongMap(Image image) {
  if (image.empty() || image.channels() > kMaxMapChannels) {
    throw InvalidArgument(concat("lat-long map: expected a W x H image with 1 to ", kMaxMapChannels,
                                 " channels, got ", image.width(), "x", image.height(), "x",
                                 image.channels()));
  }
  require_finite(image, "lat-long map");
  m_texels = std::make_shared<const FlatTexels>(std::move(image));
}

namespace {

// The read at (u, v) at mip level lod; level(l) is level l for l in [0, levels - 1].
template <int C, typename Level>
inline void read_uv(const Level& level, int levels, Vec2 uv, Filter filter, float lod, float* out) {
  auto read = [&](int l, float* dst) {
    const FlatLevel& img = level(l);
    const float x = uv.x * float(img.width), y = uv.y * float(img.height);
    if (filter == Filter::Nearest) {
      nearest_flat<C, true>(img, x, y, dst);
    } else {
      bilinear_flat<C, true>(img, x, y, dst);
    }
  };
  if (filter == Filter::Trilinear) {
    trilinear<C>(lod, levels, read, out);
  } else {
    read(level_of(lod, levels), out);
  }
}

}  // namespace

template <int C>
void LatLongMap::sample_uv(Vec2 uv, Filter filter, float lod, float* out) const {
  const FlatPyramid& pyramid = m_texels->pyramid;
  read_uv<C>([&](int l) -> const FlatLevel& { return pyramid.level(l); }, pyramid.levels(), uv, filter, lod,
             out);
}

template <int C>
void LatLongMap::area_uv(Vec2 uv, float cone_angle, float* out) const {
  const Image& image = m_texels->image;
  TexelRect rect;
  if (!latlong_area_footprint(uv.x, uv.y, cone_angle, image.width(), image.height(), rect)) {
    sample_uv<C>(uv, Filter::Bilinear, 0.0f, out);
    return;
  }
  const SummedAreaTable& table = m_area->get(image.data(), image.width(), image.height(), C);
  box_average_wrap_x(table, rect.x0, rect.y0, rect.x1, rect.y1, out);
}

void LatLongMap::map_lod_into(const Vec3& dir, Filter filter, float lod, float* out) const {
  if (filter == Filter::Area) {  // the cone the lod stands for (area_filter.h)
    map_cone_into(dir, filter, texel_angle() * std::exp2(lod), out);
    return;
  }
  if (!valid_direction(dir)) {
    std::fill(out, out + channels(), 0.0f);
    return;
  }
  const Vec2 uv = latlong_uv_fast(dir);
  with_channels(channels(), [&](auto c) { sample_uv<decltype(c)::value>(uv, filter, lod, out); });
}

void LatLongMap::map_cone_into(const Vec3& dir, Filter filter, float cone_angle, float* out) const {
  if (filter == Filter::Area) {
    if (!valid_direction(dir)) {
      std::fill(out, out + channels(), 0.0f);
      return;
    }
    const Vec2 uv = latlong_uv_fast(dir);
    with_channels(channels(), [&](auto c) { area_uv<decltype(c)::value>(uv, cone_angle, out); });
    return;
  }
  const float lod =
      filter == Filter::Trilinear ? lod_from_cone(cone_angle, texel_angle(), mip_levels()) : 0.0f;
  map_lod_into(dir, filter, lod, out);
}


template <int C>
void LatLongMap::batch_impl(const DirectionArrays& dirs, std::size_t count, Filter filter, LevelBy by,
                            const float* level, float* out) const {
  float u[kLookupBatch], v[kLookupBatch];
  latlong_uv_batch(dirs.x, dirs.y, dirs.z, count, u, v);
  // As map_cone_into / map_lod_into: a cone picks the level for Trilinear only.
  const bool cone_lod = by == LevelBy::Cone && filter == Filter::Trilinear;
  const int levels = mip_levels();
  auto lod_of = [&](std::size_t k) {
    if (!level) return 0.0f;
    return cone_lod ? lod_from_cone(level[k], texel_angle(), levels) : (by == LevelBy::Lod ? level[k] : 0.0f);
  };
  if (filter == Filter::Nearest) {
    for (std::size_t k = 0; k < count; ++k) {
      float* o = out + k * std::size_t(C);
      if (!valid_direction(Vec3(dirs.x[k], dirs.y[k], dirs.z[k]))) {
        std::fill(o, o + C, 0.0f);
        continue;
      }
      sample_uv<C>(Vec2(u[k], v[k]), filter, lod_of(k), o);
    }
    return;
  }
  // Bilinear and Trilinear (sample_uv's reads, the same operations): first the taps of every
  // lookup's one or two levels, then the blends, each lookup's texels requested kPrefetchAhead
  // lookups before they are read (the misses overlap instead of coming one after the other).
  // The levels are fetched once: pyramid.level() is an atomic load each.
  std::array<FlatLevel, 32> view;
  for (int l = 0; l < levels; ++l) view[std::size_t(l)] = m_texels->pyramid.level(l);
  BilinearTaps taps[kLookupBatch][2];
  float second[kLookupBatch];  // weight of the second level (trilinear's lod - l); 0: one level, -1: invalid
  for (std::size_t k = 0; k < count; ++k) {
    if (!valid_direction(Vec3(dirs.x[k], dirs.y[k], dirs.z[k]))) {
      second[k] = -1.0f;
      continue;
    }
    const float lod = lod_of(k);
    int first;
    float w = 0.0f;
    if (filter == Filter::Bilinear) {
      first = level_of(lod, levels);
    } else {  // trilinear() in sampling.h
      const float t = lod > 0.0f ? lod : 0.0f;
      if (t >= float(levels - 1)) {
        first = levels - 1;
      } else {
        first = int(t);
        w = t - float(first);
      }
    }
    const FlatLevel& a = view[std::size_t(first)];
    taps[k][0] = bilinear_taps<C, true>(a, u[k] * float(a.width), v[k] * float(a.height));
    if (w > 0.0f) {
      const FlatLevel& b = view[std::size_t(first + 1)];
      taps[k][1] = bilinear_taps<C, true>(b, u[k] * float(b.width), v[k] * float(b.height));
    }
    second[k] = w;
  }
  auto prefetch = [&](std::size_t k) {
    if (second[k] < 0.0f) return;
    prefetch_taps<C>(taps[k][0]);
    if (second[k] > 0.0f) prefetch_taps<C>(taps[k][1]);
  };
  constexpr std::size_t kPrefetchAhead = 16;
  for (std::size_t k = 0; k < std::min(count, kPrefetchAhead); ++k) prefetch(k);
  for (std::size_t k = 0; k < count; ++k) {
    if (k + kPrefetchAhead < count) prefetch(k + kPrefetchAhead);
    float* o = out + k * std::size_t(C);
    const float w = second[k];
    if (w < 0.0f) {
      std::fill(o, o + C, 0.0f);
      continue;
    }
    blend_taps<C>(taps[k][0], o);
    if (w > 0.0f) {
      float next[C];
      blend_taps<C>(taps[k][1], next);
      for (int c = 0; c < C; ++c) o[c] += w * (next[c] - o[c]);
    }
  }
}

void LatLongMap::map_batch_into(const DirectionArrays& dirs, std::size_t count, Filter filter, LevelBy by,
                                const float* level, float* out) const {
  if (filter == Filter::Area) {  // one lookup at a time (its reads are not the batch's bilinear ones)
    EnvironmentMap::map_batch_into(dirs, count, filter, by, level, out);
    return;
  }
  with_channels(channels(), [&](auto c) { batch_impl<decltype(c)::value>(dirs, count, filter, by, level, out); });
}

}  // namespace envmap
