#include "envmap/environment/environment_map.h"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <memory>
#include <utility>

#include "envmap/core/error.h"
#include "envmap/environment/lat_long_map.h"
#include "envmap/environment/flat_map.h"

namespace envmap {

namespace {
Color to_color(const float* v, int channels) { return channels >= 3 ? Color(v[0], v[1], v[2]) : Color(v[0]); }
}  // namespace

void EnvironmentMap::check_filter(Filter filter) const {
  if (filter != Filter::Area || layout() == Layout::LatLong || layout() == Layout::Cube) return;
  throw InvalidArgument(concat("filter \"area\" needs a latlong or cube map (its summed-area tables are per "
                               "lat-long image and per cube face), got a ", layout_name(layout()),
                               " map: convert it (envmap convert, to_latlong / to_cube) or use \"trilinear\""));
}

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

void EnvironmentMap::sample_batch(const DirectionArrays& dirs, std::size_t count, Filter filter, LevelBy by,
                                  const float* level, float* out) const {
  const std::size_t c = std::size_t(channels());
  float x[kLookupBatch], y[kLookupBatch], z[kLookupBatch];
  for (std::size_t begin = 0; begin < count; begin += kLookupBatch) {
    const std::size_t n = std::min(kLookupBatch, count - begin);
    DirectionArrays d{dirs.x + begin, dirs.y + begin, dirs.z + begin};
    if (m_rotated) {  // map_direction(), component by component in glm's order (the same bits)
      const Mat3& m = m_map_from_world;
      for (std::size_t k = 0; k < n; ++k) {
        const float dx = d.x[k], dy = d.y[k], dz = d.z[k];
        x[k] = m[0][0] * dx + m[1][0] * dy + m[2][0] * dz;
        y[k] = m[0][1] * dx + m[1][1] * dy + m[2][1] * dz;
        z[k] = m[0][2] * dx + m[1][2] * dy + m[2][2] * dz;
      }
      d = {x, y, z};
    }
    float* o = out + begin * c;
    map_batch_into(d, n, filter, by, level ? level + begin : nullptr, o);
    if (m_scaled)
      for (std::size_t k = 0; k < n; ++k) apply_scale(o + k * c);
  }
}

void EnvironmentMap::map_batch_into(const DirectionArrays& dirs, std::size_t count, Filter filter, LevelBy by,
                                    const float* level, float* out) const {
  const std::size_t c = std::size_t(channels());
  for (std::size_t k = 0; k < count; ++k) {
    const Vec3 d(dirs.x[k], dirs.y[k], dirs.z[k]);
    const float l = level ? level[k] : 0.0f;
    if (by == LevelBy::Cone) {
      map_cone_into(d, filter, l, out + k * c);
    } else {
      map_lod_into(d, filter, l, out + k * c);
    }
  }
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
