#include "envmap/environment/flat_map.h"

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

Vec2 FlatProjection::image_xy(const Vec3& d) const {
  Vec2 st;
  switch (kind) {
    case Layout::Angular:
      st = angular_st(d);
      break;
    case Layout::Fisheye: {
      st = fisheye_st(d, fov);
      const Vec2 p = 2.0f * st - 1.0f;
      // Beyond the field of view: the reflection in the lens plane (Haeberli & Segal).
      if (p.x * p.x + p.y * p.y > 1.0f) st = fisheye_st(Vec3(d.x, d.y, std::abs(d.z)), fov);
      break;
    }
    case Layout::DualFisheye: {
      const bool front = d.z >= 0.0f;
      st = fisheye_st(d, fov, front);
      return {(st.x + (front ? 0.0f : 1.0f)) * 0.5f, 1.0f - st.y};
    }
    default:
      st = spheremap_st(eye_from_world * d);
  }
  return {st.x, 1.0f - st.y};  // photo rows
}

Vec3 FlatProjection::dir(const Vec2& xy) const {
  const Vec2 st(xy.x, 1.0f - xy.y);
  switch (kind) {
    case Layout::Angular:
      return angular_dir(st);
    case Layout::Fisheye:
      return fisheye_dir(st, fov);
    case Layout::DualFisheye: {
      const bool front = xy.x < 0.5f;
      return fisheye_dir(Vec2(2.0f * xy.x - (front ? 0.0f : 1.0f), st.y), fov, front);
    }
    default:
      return glm::transpose(eye_from_world) * spheremap_dir(st);
  }
}

float FlatProjection::texel_angle(int height) const {
  const float n = float(height);
  switch (kind) {
    case Layout::Angular:
      return 2.0f * kPi / n;
    case Layout::Fisheye:
    case Layout::DualFisheye:
      return fov / n;
    default:
      return 4.0f / n;
  }
}

FlatMap::FlatMap(Image image, const FlatProjection& projection, FiniteCheck check)
    : m_projection(projection) {
  const char* what = layout_name(projection.kind);
  const bool dual = projection.kind == Layout::DualFisheye;
  if (image.empty() || image.width() != m_projection.width_for(image.height()) ||
      image.channels() > kMaxMapChannels) {
    throw InvalidArgument(concat(what, " map: expected ", dual ? "a 2N x N" : "a square S x S",
                                 " image with 1 to ", kMaxMapChannels, " channels, got ", image.width(),
                                 "x", image.height(), "x", image.channels()));
  }
  if (projection.kind == Layout::Fisheye || dual) {
    if (!(projection.fov > 0.0f && projection.fov <= 2.0f * kPi + 1e-6f)) {
      throw InvalidArgument(concat(what, " map: fov must be in (0, 360] degrees, got ",
                                   projection.fov * 180.0f / kPi, " degrees"));
    }
  }
  if (projection.kind == Layout::Sphere) check_rotation(projection.eye_from_world, "sphere map view");
  if (check == FiniteCheck::Check) require_finite(image, concat(what, " map"));
  m_texels = std::make_shared<const FlatTexels>(std::move(image));
}

template <int C>
void FlatMap::sample_impl(const Vec3& dir, Filter filter, float lod, float* out) const {
  const Vec2 xy = m_projection.image_xy(dir);
  auto read = [&](int l, float* dst) {
    const FlatLevel& img = m_texels->pyramid.level(l);
    const float x = xy.x * float(img.width), y = xy.y * float(img.height);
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

void FlatMap::map_lod_into(const Vec3& dir, Filter filter, float lod, float* out) const {
  check_filter(filter);  // Area: no summed-area tables for flat projections
  if (!valid_direction(dir)) {
    std::fill(out, out + channels(), 0.0f);
    return;
  }
  with_channels(channels(), [&](auto c) { sample_impl<decltype(c)::value>(dir, filter, lod, out); });
}

void FlatMap::map_cone_into(const Vec3& dir, Filter filter, float cone_angle, float* out) const {
  const float lod =
      filter == Filter::Trilinear ? lod_from_cone(cone_angle, texel_angle(), mip_levels()) : 0.0f;
  map_lod_into(dir, filter, lod, out);
}

SphereMap::SphereMap(Image image, const Mat3& eye_from_world, FiniteCheck check)
    : FlatMap(std::move(image), FlatProjection{Layout::Sphere, kPi, eye_from_world}, check) {}

AngularMap::AngularMap(Image image, FiniteCheck check)
    : FlatMap(std::move(image), FlatProjection{Layout::Angular, kPi, Mat3(1.0f)}, check) {}

FisheyeMap::FisheyeMap(Image image, float fov, FiniteCheck check)
    : FlatMap(std::move(image), FlatProjection{Layout::Fisheye, fov, Mat3(1.0f)}, check) {}

DualFisheyeMap::DualFisheyeMap(Image image, float fov, FiniteCheck check)
    : FlatMap(std::move(image), FlatProjection{Layout::DualFisheye, fov, Mat3(1.0f)}, check) {}

std::shared_ptr<FlatMap> make_flat_map(Image image, const FlatProjection& projection, FiniteCheck check) {
  switch (projection.kind) {
    case Layout::Angular:
      return std::make_shared<AngularMap>(std::move(image), check);
    case Layout::Fisheye:
      return std::make_shared<FisheyeMap>(std::move(image), projection.fov, check);
    case Layout::DualFisheye:
      return std::make_shared<DualFisheyeMap>(std::move(image), projection.fov, check);
    case Layout::Sphere:
      return std::make_shared<SphereMap>(std::move(image), projection.eye_from_world, check);
    default:
      throw InvalidArgument(concat("make_flat_map: ", layout_name(projection.kind), " is not a flat projection"));
  }
}

}  // namespace envmap
