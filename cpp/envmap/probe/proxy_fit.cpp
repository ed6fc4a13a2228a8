#include "envmap/probe/proxy_fit.h"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>
#include <optional>
#include <vector>

#include "envmap/accel/embree_scene.h"
#include "envmap/core/error.h"
#include "envmap/core/parallel.h"
#include "envmap/environment/mapping.h"
#include "envmap/geometry/ray.h"

namespace envmap {
namespace {

// The solid angle of the face region [-1, x] x [-1, y] at unit distance, up to a constant:
// the integral of (1 + x^2 + y^2)^(-3/2) is atan(x y / sqrt(1 + x^2 + y^2)).
double area_element(double x, double y) { return std::atan2(x * y, std::sqrt(1.0 + x * x + y * y)); }

struct TexelHit {
  bool hit = false;
  Vec3 point{0.0f};
};

}  // namespace

double cube_texel_solid_angle(int size, int i, int j) {
  const double step = 2.0 / double(size);
  const double x0 = -1.0 + i * step, x1 = x0 + step, y0 = -1.0 + j * step, y1 = y0 + step;
  return area_element(x1, y1) - area_element(x0, y1) - area_element(x1, y0) + area_element(x0, y0);
}

BoxProxyFit fit_box_proxy(const Scene& scene, const Vec3& at, int size, int threads) {
  if (!(std::isfinite(at.x) && std::isfinite(at.y) && std::isfinite(at.z))) {
    throw InvalidArgument(concat("proxy fit at must be finite, got (", at.x, ", ", at.y, ", ", at.z, ")"));
  }
  if (size < 1 || size > kMaxProxyFitSize) {
    throw InvalidArgument(concat("proxy fit size must be in [1, ", kMaxProxyFitSize, "], got ", size));
  }
  const auto& objects = scene.objects();
  const std::size_t n = std::size_t(size), rows = 6 * n;
  std::vector<TexelHit> hits(rows * n);
  if (!objects.empty()) {
    const EmbreeScene& accel = scene.embree_scene(false);  // geometry id = object id
    parallel_for(rows, 1, threads, [&](std::size_t begin, std::size_t end) {
      for (std::size_t row = begin; row < end; ++row) {
        const int face = int(row / n), j = int(row % n);
        for (int i = 0; i < size; ++i) {
          Ray ray;
          ray.origin = at;
          ray.direction = cube_dir(face, (Vec2(float(i), float(j)) + 0.5f) / float(size));
          std::optional<Hit> hit = accel.intersect(ray);
          // Through role=object geometry: on along the same ray, just past the hit.
          while (hit && objects[hit->geometry_id].role == Role::Object) {
            ray.t_min = std::nextafter(hit->t * (1.0f + 1e-6f), std::numeric_limits<float>::infinity());
            hit = accel.intersect(ray);
          }
          if (hit) hits[row * n + std::size_t(i)] = {true, ray.origin + hit->t * ray.direction};
        }
      }
    });
  }
  BoxProxyFit fit;
  fit.box = {Vec3(std::numeric_limits<float>::infinity()), Vec3(-std::numeric_limits<float>::infinity())};
  double open = 0.0;
  for (std::size_t row = 0; row < rows; ++row) {
    for (std::size_t i = 0; i < n; ++i) {
      const TexelHit& h = hits[row * n + i];
      if (!h.hit) {
        open += cube_texel_solid_angle(size, int(i), int(row % n));
        continue;
      }
      fit.box.min = glm::min(fit.box.min, h.point);
      fit.box.max = glm::max(fit.box.max, h.point);
    }
  }
  fit.open_fraction = std::min(1.0, open / (4.0 * kPiD));
  // Points in one plane come out a few ulps apart: flat is thinner than 1e-5 of the largest side.
  const Vec3 extent = fit.box.max - fit.box.min;
  const float largest = std::max({extent.x, extent.y, extent.z});
  for (int a = 0; a < 3; ++a) {
    if (!(extent[a] > 1e-5f * largest)) {
      throw InvalidArgument(concat("proxy fit: the environment surfaces visible from (", at.x, ", ", at.y, ", ",
                                   at.z, ") bound no box (",
                                   fit.open_fraction >= 1.0 ? "none is visible" : "they are flat along an axis",
                                   ")"));
    }
  }
  return fit;
}

}  // namespace envmap
