#include "envmap/environment/lat_long_map.h"

#include <algorithm>
#include <array>
#include <cstddef>
#include <cmath>
#include <memory>
#include <utility>

#include "envmap/core/error.h"
#include "envmap/environment/latlong_batch.h"
#include "envmap/image/finite.h"

namespace envmap {

LatLongMap::LatLongMap(Image image, FiniteCheck check) {
  if (image.empty() || image.channels() > kMaxMapChannels) {
    throw InvalidArgument(concat("lat-long map: expected a W x H image with 1 to ", kMaxMapChannels,
                                 " channels, got ", image.width(), "x", image.height(), "x",
                                 image.channels()));
  }
  if (double(image.width()) * double(image.height()) >= 4294967296.0) {  // latlong_batch.h's texel indices
    throw InvalidArgument(concat("lat-long map: at most 2^32 - 1 texels, got ", image.width(), "x",
                                 image.height()));
  }
  if (check == FiniteCheck::Check) require_finite(image, "lat-long map");
  m_texels = std::make_shared<const FlatTexels>(std::move(image));
}

template <int C>
void LatLongMap::sample_uv(Vec2 uv, Filter filter, float lod, float* out) const {
  const FlatPyramid& pyramid = m_texels->pyramid;
  auto read = [&](int l, float* dst) {
    const FlatLevel& img = pyramid.level(l);
    const float x = uv.x * float(img.width), y = uv.y * float(img.height);
    if (filter == Filter::Nearest) {
      nearest_flat<C, true>(img, x, y, dst);
    } else {
      bilinear_flat<C, true>(img, x, y, dst);
    }
  };
  if (filter == Filter::Trilinear) {
    trilinear<C>(lod, pyramid.levels(), read, out);
  } else {
    read(level_of(lod, pyramid.levels()), out);
  }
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
  float lods[kLookupBatch];
  const float* lod = by == LevelBy::Lod ? level : nullptr;  // nullptr: level 0
  if (cone_lod && level) {
    for (std::size_t k = 0; k < count; ++k) lods[k] = lod_from_cone(level[k], texel_angle(), levels);
    lod = lods;
  }
  if (filter == Filter::Nearest) {
    for (std::size_t k = 0; k < count; ++k) {
      float* o = out + k * std::size_t(C);
      if (!valid_direction(Vec3(dirs.x[k], dirs.y[k], dirs.z[k]))) {
        std::fill(o, o + C, 0.0f);
        continue;
      }
      sample_uv<C>(Vec2(u[k], v[k]), filter, lod ? lod[k] : 0.0f, o);
    }
    return;
  }
  // Bilinear and Trilinear: each lookup's level (and trilinear()'s weight of the next one), then
  // the reads of all of them (latlong_batch.h: sample_uv's reads, vectorised, the same bits).
  std::array<FlatLevel, 32> view;  // fetched once: pyramid.level() is an atomic load each
  for (int l = 0; l < levels; ++l) view[std::size_t(l)] = m_texels->pyramid.level(l);
  int first[kLookupBatch];
  float blend[kLookupBatch];
  plan_latlong_reads(dirs.x, dirs.y, dirs.z, lod, count, levels, filter == Filter::Trilinear, first, blend);
  read_latlong_batch(view.data(), levels, C, LatLongReads{u, v, first, blend}, count, out);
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
