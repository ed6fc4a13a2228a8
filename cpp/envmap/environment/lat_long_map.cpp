#include "envmap/environment/lat_long_map.h"

#include <algorithm>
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

template <int C>
void LatLongMap::sample_impl(const Vec3& dir, Filter filter, float lod, float* out) const {
  const Vec2 uv = latlong_uv_fast(dir);
  auto read = [&](int l, float* dst) {
    const FlatLevel& img = m_texels->pyramid.level(l);
    const float x = uv.x * float(img.width), y = uv.y * float(img.height);
    if (filter == Filter::Nearest) {
      nearest_flat<C, true>(img, x, y, dst);
    } else {
      bilinear_flat<C, true>(img, x, y, dst);
    }
  };
  if (filter == Filter::Trilinear) {
    trilinear<C>(lod, m_texels->pyramid.levels(), read, out);
  } else {
    read(level_of(lod, m_texels->pyramid.levels()), out);
  }
}

void LatLongMap::map_lod_into(const Vec3& dir, Filter filter, float lod, float* out) const {
  if (!valid_direction(dir)) {
    std::fill(out, out + channels(), 0.0f);
    return;
  }
  with_channels(channels(), [&](auto c) { sample_impl<decltype(c)::value>(dir, filter, lod, out); });
}

void LatLongMap::map_cone_into(const Vec3& dir, Filter filter, float cone_angle, float* out) const {
  const float lod =
      filter == Filter::Trilinear ? lod_from_cone(cone_angle, texel_angle(), mip_levels()) : 0.0f;
  map_lod_into(dir, filter, lod, out);
}

}  // namespace envmap
