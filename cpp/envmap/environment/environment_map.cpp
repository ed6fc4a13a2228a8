#include "envmap/environment/environment_map.h"

#include <cmath>
#include <memory>
#include <utility>

#include "envmap/core/error.h"
#include "envmap/environment/lat_long_map.h"
#include "envmap/environment/flat_map.h"

namespace envmap {

namespace {
Color to_color(const float* v, int channels) { return channels >= 3 ? Color(v[0], v[1], v[2]) : Color(v[0]); }
}  // namespace

Color EnvironmentMap::sample(const Vec3& dir, Filter filter, float cone_angle) const {
  float out[kMaxMapChannels];
  sample_cone_into(dir, filter, cone_angle, out);
  return to_color(out, channels());
}

Color EnvironmentMap::sample_lod(const Vec3& dir, Filter filter, float lod) const {
  float out[kMaxMapChannels];
  sample_lod_into(dir, filter, lod, out);
  return to_color(out, channels());
}

std::shared_ptr<EnvironmentMap> EnvironmentMap::with_transform(const Mat3& to_world, float scale) const {
  for (int c = 0; c < 3; ++c)
    for (int r = 0; r < 3; ++r)
      if (!std::isfinite(to_world[c][r]))
        throw InvalidArgument(concat("to_world: expected a finite rotation matrix, got ", to_world[c][r],
                                     " at row ", r, ", column ", c));
  check_rotation(to_world, "to_world");
  if (!std::isfinite(scale) || scale < 0.0f)
    throw InvalidArgument(concat("scale: expected a finite number >= 0, got ", scale));
  std::shared_ptr<EnvironmentMap> out = clone();
  out->m_to_world = to_world;
  // The transpose is the exact inverse of a rotation; a matrix within 1e-4 of one is used as given.
  out->m_map_from_world = glm::transpose(to_world);
  out->m_rotated = to_world != Mat3(1.0f);
  out->m_scale = scale;
  out->m_scaled = scale != 1.0f;
  return out;
}

std::shared_ptr<const EnvironmentMap> make_constant_environment(const Color& radiance) {
  Image image(2, 1, 3);
  for (int x = 0; x < 2; ++x) image.set_rgb(x, 0, radiance);
  return std::make_shared<LatLongMap>(std::move(image));
}

}  // namespace envmap
