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

#include <algorithm>
#include <cmath>

#include "envmap/core/types.h"
#include "envmap/geometry/ray.h"

namespace envmap {

/// Whether the ray origin + t d, t in [t_min, t_max], hits the sphere (center, radius), with the
/// hit's ray parameter in `t` (unspecified on a miss). Any direction length > 0. Without branches
/// (selects only), so that sphere_batch.cpp's loops over many rays vectorise it: every lane runs
/// these operations in this order, so a batch gives each ray the bits of a call for it alone.
inline bool intersect_sphere(const Vec3& center, float radius, const Vec3& origin, const Vec3& d, float t_min,
                             float t_max, float& t) {
  const Vec3 f = origin - center;
  const float a = glm::dot(d, d);
  const float b = -glm::dot(f, d) / a;  // the ray parameter closest to the centre
  const Vec3 v = f + b * d;             // the centre to that closest point
  const float disc = radius * radius - glm::dot(v, v);
  // A miss (disc < 0) takes the root of 0 rather than of a negative (no errno, no NaN).
  const float h = std::sqrt(std::max(disc, 0.0f) / a);      // from the closest point to either root, in t
  const float c = (glm::dot(f, f) - radius * radius) / a;  // the product of the roots
  // q: the root without cancellation; the other from t0 t1 = c.
  const float q = b >= 0.0f ? b + h : b - h;
  const float other = q != 0.0f ? c / q : 0.0f;
  // std::fmin / fmax as x86's minss / maxss compute them (the same for the finite roots here).
  const float near = q < other ? q : other, far = q > other ? q : other;
  const bool near_in = (near >= t_min) & (near <= t_max), far_in = (far >= t_min) & (far <= t_max);
  t = near_in ? near : far;
  return (disc >= 0.0f) & (near_in | far_in);
}

/// intersect_sphere() of `ray`.
inline bool intersect_sphere(const Vec3& center, float radius, const Ray& ray, float& t) {
  return intersect_sphere(center, radius, ray.origin, ray.direction, ray.t_min, ray.t_max, t);
}

/// The outward unit normal of the sphere about `center` at the hit origin + t d.
inline Vec3 sphere_normal(const Vec3& center, const Vec3& origin, const Vec3& d, float t) {
  const Vec3 n = origin + t * d - center;
  return n / glm::length(n);
}

}  // namespace envmap
