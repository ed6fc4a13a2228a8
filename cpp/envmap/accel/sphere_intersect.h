#pragma once
/// The closed-form intersection of a ray with an exact sphere, for the few spheres EmbreeScene
/// intersects itself (cheaper than a BVH traversal for them). Semantics as Embree's
/// RTC_GEOMETRY_TYPE_SPHERE_POINT: the nearer root in [t_min, t_max], else the farther one, so a
/// ray starting inside (glass) hits the far side.
///
/// Precision (Haines et al., "Precision Improvements for Ray/Sphere Intersection", Ray Tracing
/// Gems 2019): the discriminant from the distance of the centre to the ray's line, r^2 - |v|^2,
/// not b^2 - c (which cancels for far origins and small spheres), and the root of smaller
/// magnitude from c / q (Vieta), not b - h (which cancels for origins on the surface).

#include <cmath>

#include "envmap/core/types.h"
#include "envmap/geometry/ray.h"

namespace envmap {

/// Whether `ray` hits the sphere (center, radius), with the hit's ray parameter in `t`. Any
/// direction length > 0.
inline bool intersect_sphere(const Vec3& center, float radius, const Ray& ray, float& t) {
  const Vec3 f = ray.origin - center;
  const Vec3& d = ray.direction;
  const float a = glm::dot(d, d);
  const float b = -glm::dot(f, d) / a;  // the ray parameter closest to the centre
  const Vec3 v = f + b * d;             // the centre to that closest point
  const float disc = radius * radius - glm::dot(v, v);
  if (!(disc >= 0.0f)) return false;
  const float h = std::sqrt(disc / a);   // from the closest point to either root, in t
  const float c = (glm::dot(f, f) - radius * radius) / a;  // the product of the roots
  // q: the root without cancellation; the other from t0 t1 = c.
  const float q = b >= 0.0f ? b + h : b - h;
  const float other = q != 0.0f ? c / q : 0.0f;
  const float near = std::fmin(q, other), far = std::fmax(q, other);
  if (near >= ray.t_min && near <= ray.t_max) {
    t = near;
    return true;
  }
  if (far >= ray.t_min && far <= ray.t_max) {
    t = far;
    return true;
  }
  return false;
}

}  // namespace envmap
