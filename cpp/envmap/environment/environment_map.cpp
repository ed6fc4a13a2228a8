#include <utility>

#include "envmap/environment/environment_map.h"

#include "envmap/core/error.h"
#include "envmap/environment/lat_long_map.h"

namespace envmap {

Filter parse_filter(const std::string& name) {
  if (name == "nearest") return Filter::Nearest;
  if (name == "bilinear") return Filter::Bilinear;
  if (name == "trilinear") return Filter::Trilinear;
  throw InvalidArgument(concat("unknown filter '", name, "': expected one of nearest, bilinear, trilinear"));
}

const char* filter_name(Filter filter) {
  switch (filter) {
    case Filter::Nearest:
      return "nearest";
    case Filter::Bilinear:
      return "bilinear";
    default:
      return "trilinear";
  }
}

const char* layout_name(Layout layout) {
  switch (layout) {
    case Layout::LatLong:
      return "latlong";
    case Layout::Cube:
      return "cube";
    default:
      return "sphere";
  }
}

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
