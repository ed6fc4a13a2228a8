// The built-in environments, written to follow python/envmap/environments.py operation by
// operation (same order of arithmetic in double), so the two agree to float rounding.
#include "envmap/environment/builtin_environments.h"

#include <algorithm>
#include <cmath>
#include <cstddef>

#include "envmap/core/error.h"
#include "envmap/core/parallel.h"

namespace envmap {
namespace {

void check_width(int width) {
  if (width < 2 || width > kMaxBuiltinWidth || width % 2) {
    throw InvalidArgument(concat("width is ", width, "; expected an even integer in 2..", kMaxBuiltinWidth));
  }
}

double radians(double degrees) { return degrees * (kPiD / 180.0); }
double clip(double x, double lo, double hi) { return std::min(std::max(x, lo), hi); }

// Fills a W x W/2 image by calling texel(direction) at each texel centre.
template <typename F>
Image lat_long_image(int width, F&& texel) {
  check_width(width);
  const int height = width / 2;
  Image image(width, height, 3);
  parallel_for(std::size_t(height), 8, 0, [&](std::size_t begin, std::size_t end) {
    for (std::size_t j = begin; j < end; ++j) {
      const double v = (double(j) + 0.5) / height, sin_v = std::sin(kPiD * v);
      for (int i = 0; i < width; ++i) {
        const double u = (i + 0.5) / width;
        const DVec3 d(std::sin(2 * kPiD * u) * sin_v, std::cos(kPiD * v), -std::cos(2 * kPiD * u) * sin_v);
        const DVec3 rgb = texel(d);
        image.set_rgb(i, int(j), Color(rgb));
      }
    }
  });
  return image;
}

}  // namespace

Image sky_environment(int width, const DVec3& sun_direction, double sun_intensity) {
  check_width(width);
  const double length = std::sqrt(glm::dot(sun_direction, sun_direction));
  if (!(length > 0) || !std::isfinite(length)) {
    throw InvalidArgument("sun_direction: expected a finite nonzero vector");
  }
  if (sun_direction.y < 0)
    throw InvalidArgument("sun_direction: expected the sun at or above the horizon (y >= 0)");
  if (!(sun_intensity > 0) || !std::isfinite(sun_intensity)) {
    throw InvalidArgument(concat("sun_intensity is ", sun_intensity, "; expected a finite number > 0"));
  }
  const DVec3 sun = sun_direction / length;
  const DVec3 zenith(0.13, 0.32, 0.85), horizon(0.85, 0.92, 1.05);
  const DVec3 light(0.26, 0.24, 0.21), dark(0.07, 0.065, 0.06), haze = 0.4 * horizon;
  const DVec3 sun_rgb(1.0, 0.92, 0.8);
  const double radius = std::max(radians(1.0), 1.5 * 2.0 * kPiD / width);
  return lat_long_image(width, [&](const DVec3& d) {
    const double y = d.y;
    if (y < 0) {
      // Ground: the ray meets the plane y = -1; the checker fades out toward the horizon,
      // where its squares would shrink below a texel.
      const double distance = -1.0 / y;
      const double x = d.x * distance, z = d.z * distance;
      const double sum = std::floor(x) + std::floor(z);
      const double checker = sum - 2.0 * std::floor(sum / 2.0);  // Python's % 2.0 (non-negative)
      const double depth = clip(-y, 0.0, 1.0);
      const double contrast = clip((depth - 0.03) / 0.27, 0.0, 1.0);
      const DVec3 tiles = 0.5 * (light + dark) + (checker - 0.5) * (light - dark) * contrast;
      return haze + (tiles - haze) * clip(depth / 0.15, 0.0, 1.0);
    }
    const double f = 1.0 - clip(y, 0.0, 1.0);
    DVec3 rgb = zenith + (horizon - zenith) * (f * f * f);
    const double gamma = std::acos(clip(d.x * sun.x + d.y * sun.y + d.z * sun.z, -1.0, 1.0));
    const double glow = 0.6 * std::exp(-gamma / radians(3.0)) + 0.2 * std::exp(-gamma / radians(20.0));
    const double x_disc = clip(gamma / radius, 0.0, 1.0);
    const double disc =
        gamma < radius ? sun_intensity * (1.0 - 0.4 * (1.0 - std::sqrt(1.0 - x_disc * x_disc))) : 0.0;
    return rgb + sun_rgb * (glow + disc);
  });
}

Image axes_environment(int width) {
  check_width(width);
  static const DVec3 hues[6] = {{1, 0, 0}, {0, 1, 1}, {0, 1, 0}, {1, 0, 1}, {0, 0, 1}, {1, 1, 0}};
  const double step = radians(30.0), half_width = 0.75 * 2.0 * kPiD / width;
  const auto off_grid = [](double angle, double grid) {
    return std::abs(angle - grid * std::nearbyint(angle / grid));
  };
  return lat_long_image(width, [&](const DVec3& d) {
    const DVec3 a = glm::abs(d);
    const int axis = (a.z >= a.y && a.z >= a.x) ? 2 : (a.y >= a.x ? 1 : 0);
    const DVec3 hue = hues[2 * axis + (d[axis] < 0 ? 1 : 0)];
    const double latitude = std::asin(clip(d.y, -1.0, 1.0));
    const double longitude = std::atan2(-d.x, d.z);
    // Distances along the sphere: a longitude offset shrinks by cos(latitude). Meridians stop
    // at ±60° (they would crowd the poles), except the four through the horizontal axes.
    const double shrink = std::cos(latitude);
    const bool polar = std::abs(latitude) > 2 * step + half_width;
    const bool on_line = off_grid(latitude, step) < half_width ||
                         (off_grid(longitude, step) * shrink < half_width && !polar) ||
                         off_grid(longitude, 0.5 * kPiD) * shrink < half_width;
    return on_line ? 0.25 * hue : hue;
  });
}

Image builtin_environment(const std::string& name, int width) {
  switch (kBuiltinEnvironmentNames.parse(name)) {
    case BuiltinEnvironment::Sky:
      return sky_environment(width);
    case BuiltinEnvironment::Axes:
      return axes_environment(width);
  }
  return {};
}

}  // namespace envmap
