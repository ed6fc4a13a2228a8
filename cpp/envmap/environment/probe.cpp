#include "envmap/environment/probe.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>

#include "envmap/core/error.h"

namespace envmap {
namespace {

bool finite(const Vec3& v) { return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z); }

std::string str(const Vec3& v) { return concat("(", v.x, ", ", v.y, ", ", v.z, ")"); }

}  // namespace

Probe::Probe(std::shared_ptr<const EnvironmentMap> map, const Vec3& at) : m_map(std::move(map)), m_at(at) {
  if (!m_map) throw InvalidArgument("probe map must not be None/null");
  if (!finite(at)) throw InvalidArgument(concat("probe at must be finite, got ", str(at)));
}

Probe::Probe(std::shared_ptr<const EnvironmentMap> map, const Vec3& at, const BoxProxy& box)
    : Probe(std::move(map), at) {
  for (int a = 0; a < 3; ++a) {
    if (!(std::isfinite(box.min[a]) && std::isfinite(box.max[a]) && box.min[a] < box.max[a])) {
      throw InvalidArgument(concat("probe proxy box must be finite with min < max on every axis, got min ",
                                   str(box.min), " max ", str(box.max)));
    }
  }
  m_parallax = Parallax::Box;
  m_box = box;
}

Probe::Probe(std::shared_ptr<const EnvironmentMap> map, const Vec3& at, const SphereProxy& sphere)
    : Probe(std::move(map), at) {
  if (!finite(sphere.center) || !(std::isfinite(sphere.radius) && sphere.radius > 0.0f)) {
    throw InvalidArgument(
        concat("probe proxy sphere must have a finite centre and a finite radius > 0, got centre ",
               str(sphere.center), " radius ", sphere.radius));
  }
  m_parallax = Parallax::Sphere;
  m_sphere = sphere;
}

std::optional<Vec3> Probe::proxy_exit(const Vec3& point, const Vec3& dir) const {
  switch (m_parallax) {
    case Parallax::None:
      return std::nullopt;
    case Parallax::Box: {
      float t = std::numeric_limits<float>::infinity();
      for (int a = 0; a < 3; ++a) {
        if (!(point[a] >= m_box.min[a] && point[a] <= m_box.max[a])) return std::nullopt;  // outside (or NaN)
        if (dir[a] == 0.0f) continue;
        t = std::min(t, ((dir[a] > 0.0f ? m_box.max[a] : m_box.min[a]) - point[a]) / dir[a]);
      }
      if (!std::isfinite(t)) return std::nullopt;  // dir = 0
      return point + t * dir;
    }
    case Parallax::Sphere: {
      const Vec3 d = glm::normalize(dir);
      const Vec3 pc = point - m_sphere.center;
      const float c = glm::dot(pc, pc) - m_sphere.radius * m_sphere.radius;
      if (!(c <= 0.0f)) return std::nullopt;  // outside (or NaN)
      // The root >= 0 of t^2 + 2 b t + c: -b + sqrt(b^2 - c), as -c / (b + sqrt) when b > 0 so
      // that it does not cancel.
      const float b = glm::dot(d, pc), root = std::sqrt(b * b - c);
      return point + (b > 0.0f ? -c / (b + root) : root - b) * d;
    }
  }
  return std::nullopt;
}

Vec3 Probe::lookup_direction(const Vec3& point, const Vec3& dir) const {
  const std::optional<Vec3> exit_point = proxy_exit(point, dir);
  if (!exit_point) return dir;
  const Vec3 corrected = *exit_point - m_at;
  return corrected == Vec3(0.0f) ? dir : corrected;
}

}  // namespace envmap
