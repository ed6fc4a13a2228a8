#include "envmap/environment/sphere_map.h"

#include <algorithm>
#include <cmath>
#include <memory>
#include <utility>

#include "envmap/core/error.h"
#include "envmap/environment/mapping.h"
#include "envmap/environment/sampling.h"
#include "envmap/image/finite.h"

namespace envmap {

void check_rotation(const Mat3& m, const char* what) {
  // 1e-4 admits matrices typed with 5 significant digits or composed in float.
  const Mat3 should_be_identity = glm::transpose(m) * m;
  float worst = 0.0f;
  for (int c = 0; c < 3; ++c)
    for (int r = 0; r < 3; ++r)
      worst = std::max(worst, std::abs(should_be_identity[c][r] - (c == r ? 1.0f : 0.0f)));
  const float det = glm::determinant(m);
  if (!(worst <= 1e-4f) || !(det > 0.0f)) {
    throw InvalidArgument(
        concat(what, ": expected a rotation matrix (orthonormal, determinant +1), got |M^T M - I| = ", worst,
               ", det = ", det));
  }
}

SphereMap::SphereMap(Image image, const Mat3& eye_from_world)
    : m_eye_from_world(eye_from_world) {
  if (image.empty() || image.width() != image.height() || image.channels() > kMaxMapChannels) {
    throw InvalidArgument(concat("sphere map: expected a square S x S image with 1 to ", kMaxMapChannels,
                                 " channels, got ", image.width(), "x", image.height(), "x",
                                 image.channels()));
  }
  check_rotation(eye_from_world, "sphere map view");
  require_finite(image, "sphere map");
  m_texels = std::make_shared<const Texels>(std::move(image));
}

template <int C>
void SphereMap::sample_impl(const Vec3& dir, Filter filter, float lod, float* out) const {
  const Vec2 st = spheremap_st(m_eye_from_world * dir);
  auto read = [&](int l, float* dst) {
    const FlatLevel& img = m_texels->pyramid.level(l);
    // Photo convention: row coordinate y = (1 - t) S.
    const float x = st.x * float(img.width), y = (1.0f - st.y) * float(img.height);
    if (filter == Filter::Nearest) {
      nearest_flat<C, false>(img, x, y, dst);
    } else {
      bilinear_flat<C, false>(img, x, y, dst);
    }
  };
  if (filter == Filter::Trilinear) {
    trilinear<C>(lod, m_texels->pyramid.levels(), read, out);
  } else {
    read(level_of(lod, m_texels->pyramid.levels()), out);
  }
}

void SphereMap::map_lod_into(const Vec3& dir, Filter filter, float lod, float* out) const {
  if (!valid_direction(dir)) {
    std::fill(out, out + channels(), 0.0f);
    return;
  }
  with_channels(channels(), [&](auto c) { sample_impl<decltype(c)::value>(dir, filter, lod, out); });
}

void SphereMap::map_cone_into(const Vec3& dir, Filter filter, float cone_angle, float* out) const {
  const float lod =
      filter == Filter::Trilinear ? lod_from_cone(cone_angle, texel_angle(), mip_levels()) : 0.0f;
  map_lod_into(dir, filter, lod, out);
}

}  // namespace envmap
