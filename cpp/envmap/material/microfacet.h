#pragma once
/// The GGX (Trowbridge-Reitz) microfacet distribution, isotropic, with roughness `alpha` (GGX
/// alpha itself: Mitsuba's `alpha`, pbrt-v4's roughness without remapping), in a LOCAL frame
/// whose +z is the macro-surface normal. Directions are unit and point AWAY from the surface.
///
///   D(m)      = alpha^2 / (pi (cos^2 theta_m (alpha^2 - 1) + 1)^2)      (m.z > 0, else 0)
///   Lambda(w) = (sqrt(1 + alpha^2 tan^2 theta_w) - 1) / 2
///   G1(w)     = 1 / (1 + Lambda(w))                                 (Smith masking)
///   G2(o, i)  = 1 / (1 + Lambda(o) + Lambda(i))          (height-correlated masking-shadowing)
///   D_o(m)    = G1(o) max(0, o.m) D(m) / o.z        (the distribution of visible normals)
/// sample_visible_normal() draws m from D_o (Heitz 2018, "Sampling the GGX Distribution of
/// Visible Normals", JCGT 7(4)): stretch o to the alpha = 1 configuration, sample the
/// projected hemisphere as a disk whose far half is squashed by the view, unstretch.
/// Nothing here checks its inputs (called per ray); alpha > 0.

#include <algorithm>
#include <cmath>

#include "envmap/core/types.h"

namespace envmap {

/// An orthonormal basis (t, b, n) about unit `n` (Duff et al. 2017, "Building an Orthonormal
/// Basis, Revisited"): continuous except across n.z = 0's sign.
struct LocalFrame {
  Vec3 t, b, n;
  explicit LocalFrame(const Vec3& normal) : n(normal) {
    const float sign = std::copysign(1.0f, n.z);
    const float a = -1.0f / (sign + n.z);
    const float c = n.x * n.y * a;
    t = Vec3(1.0f + sign * n.x * n.x * a, sign * c, -sign * n.x);
    b = Vec3(c, sign + n.y * n.y * a, -n.y);
  }
  Vec3 to_local(const Vec3& w) const { return {glm::dot(w, t), glm::dot(w, b), glm::dot(w, n)}; }
  Vec3 to_world(const Vec3& w) const { return w.x * t + w.y * b + w.z * n; }
};

/// D(m) above; 0 for m.z <= 0.
inline float ggx_d(const Vec3& m, float alpha) {
  if (m.z <= 0.0f) return 0.0f;
  const float a2 = alpha * alpha;
  const float c2 = m.z * m.z;
  const float denom = c2 * (a2 - 1.0f) + 1.0f;
  return a2 / (kPi * denom * denom);
}

/// Smith's Lambda(w) above (|w.z| used, so it serves either side).
inline float ggx_lambda(const Vec3& w, float alpha) {
  const float c2 = w.z * w.z;
  if (c2 <= 0.0f) return INFINITY;
  const float tan2 = std::max(0.0f, 1.0f - c2) / c2;
  return 0.5f * (std::sqrt(1.0f + alpha * alpha * tan2) - 1.0f);
}

inline float ggx_g1(const Vec3& w, float alpha) { return 1.0f / (1.0f + ggx_lambda(w, alpha)); }

/// Height-correlated G2(o, i) above.
inline float ggx_g2(const Vec3& o, const Vec3& i, float alpha) {
  return 1.0f / (1.0f + ggx_lambda(o, alpha) + ggx_lambda(i, alpha));
}

/// D_o(m) above: the density (per solid angle of m) of sample_visible_normal(o, ...). o.z > 0.
inline float ggx_visible_pdf(const Vec3& o, const Vec3& m, float alpha) {
  const float om = glm::dot(o, m);
  if (om <= 0.0f || o.z <= 0.0f) return 0.0f;
  return ggx_g1(o, alpha) * om * ggx_d(m, alpha) / o.z;
}

/// A microfacet normal m drawn from D_o for the view direction o (o.z > 0), from two
/// uniform numbers u1, u2 in [0, 1).
inline Vec3 sample_visible_normal(const Vec3& o, float alpha, float u1, float u2) {
  const Vec3 vh = glm::normalize(Vec3(alpha * o.x, alpha * o.y, o.z));  // stretched view
  const float len2 = vh.x * vh.x + vh.y * vh.y;
  const Vec3 t1 = len2 > 0.0f ? Vec3(-vh.y, vh.x, 0.0f) / std::sqrt(len2) : Vec3(1.0f, 0.0f, 0.0f);
  const Vec3 t2 = glm::cross(vh, t1);
  const float r = std::sqrt(u1), phi = 2.0f * kPi * u2;
  const float p1 = r * std::cos(phi);
  const float s = 0.5f * (1.0f + vh.z);
  const float p2 = (1.0f - s) * std::sqrt(std::max(0.0f, 1.0f - p1 * p1)) + s * r * std::sin(phi);
  const float p3 = std::sqrt(std::max(0.0f, 1.0f - p1 * p1 - p2 * p2));
  const Vec3 nh = p1 * t1 + p2 * t2 + p3 * vh;
  return glm::normalize(Vec3(alpha * nh.x, alpha * nh.y, std::max(1e-7f, nh.z)));  // unstretch
}

/// Unpolarised reflectance of a conductor of complex index eta + i k (relative to the outside
/// medium) at cos_i in [0, 1], per channel: the exact Fresnel equations
///   Rs = (a^2 + b^2 - 2 a c + c^2) / (a^2 + b^2 + 2 a c + c^2),
///   Rp = Rs (a^2 + b^2 - 2 a s t + s^2 t^2) / (a^2 + b^2 + 2 a s t + s^2 t^2),
/// with c = cos_i, s = sin_i, t = tan_i and a^2 + b^2 = sqrt((eta^2 - k^2 - s^2)^2 + 4 eta^2 k^2),
/// a^2 = (a^2 + b^2 + eta^2 - k^2 - s^2) / 2; k = 0 with eta > 1 gives the dielectric value.
inline float fresnel_conductor(float cos_i, float eta, float k) {
  const float c = std::min(1.0f, std::max(0.0f, cos_i));
  const float s2 = 1.0f - c * c;
  const float t0 = eta * eta - k * k - s2;
  const float a2b2 = std::sqrt(std::max(0.0f, t0 * t0 + 4.0f * eta * eta * k * k));
  const float a = std::sqrt(std::max(0.0f, 0.5f * (a2b2 + t0)));
  const float rs = (a2b2 - 2.0f * a * c + c * c) / (a2b2 + 2.0f * a * c + c * c);
  const float st = c > 0.0f ? s2 / c : INFINITY;  // s * tan = s^2 / c
  if (!std::isfinite(st)) return 1.0f;
  const float rp = rs * (a2b2 - 2.0f * a * st + st * st) / (a2b2 + 2.0f * a * st + st * st);
  return 0.5f * (rs + rp);
}

inline Color fresnel_conductor(float cos_i, const Color& eta, const Color& k) {
  return {fresnel_conductor(cos_i, eta.r, k.r), fresnel_conductor(cos_i, eta.g, k.g),
          fresnel_conductor(cos_i, eta.b, k.b)};
}

}  // namespace envmap
