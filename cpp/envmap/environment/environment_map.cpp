#include <utility>

#include "envmap/environment/environment_map.h"

#include "envmap/core/error.h"
#include "envmap/environment/lat_long_map.h"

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

std::shared_ptr<const EnvironmentMap> make_constant_environment(const Color& radiance) {
  Image image(2, 1, 3);
  for (int x = 0; x < 2; ++x) image.set_rgb(x, 0, radiance);
  return std::make_shared<LatLongMap>(std::move(image));
}

}  // namespace envmap
