#pragma once
/// Direction maths at a surface: reflection, refraction (Snell), dielectric Fresnel
/// reflectance and Schlick's approximation, and the index-of-refraction presets.
///
/// The one convention (GLSL's, and the report's), used by every caller:
///   - the incident direction `i` is a unit vector pointing TOWARD the surface;
///   - the normal `n` is a unit vector facing against it: dot(n, i) <= 0;
///   - `eta` = n1 / n2, with n1 the index on the side `i` comes from and n2 the other side;
///   - cosines passed to fresnel()/schlick() are the absolute cosine of the angle of
///     incidence, cos_i = -dot(n, i), in [0, 1] (1 = normal incidence, 0 = grazing).
/// Inputs are not checked here (these run per ray); the Python-facing layer validates them.
/// Everything is a template over the scalar type T: float for the renderer, double for
/// callers passing float64 arrays. GLM's reflect/refract are called only in this file.

#include <glm/geometric.hpp>

#include <cmath>
#include <string>
#include <string_view>

#include "envmap/core/error.h"
#include "envmap/core/types.h"

namespace envmap {

/// Mirror reflection r = i - 2 n (n . i): unit when i and n are unit, pointing away from the
/// surface on the side `i` came from. Independent of the sign of n.
template <typename T>
glm::vec<3, T> reflect(const glm::vec<3, T>& i, const glm::vec<3, T>& n) {
  return glm::reflect(i, n);
}

/// The result of refract(): the transmitted direction, or the zero vector with tir = true.
template <typename T>
struct Refraction {
  glm::vec<3, T> direction;  ///< unit transmitted direction; (0, 0, 0) under total internal reflection
  bool tir;                  ///< total internal reflection: sin^2(theta_t) = eta^2 (1 - cos^2 theta_i) > 1
};

/// Snell's law n1 sin(theta_i) = n2 sin(theta_t) with eta = n1 / n2, exactly as GLSL's
/// refract(): t = eta i - (eta (n.i) + sqrt(k)) n with k = 1 - eta^2 (1 - (n.i)^2), unit for
/// unit i and n; where k < 0 (sin^2 theta_t > 1) the zero vector and tir = true.
/// Requires dot(n, i) <= 0 (n faces against i) and eta > 0.
template <typename T>
Refraction<T> refract(const glm::vec<3, T>& i, const glm::vec<3, T>& n, T eta) {
  const T n_dot_i = glm::dot(n, i);
  const T k = T(1) - eta * eta * (T(1) - n_dot_i * n_dot_i);
  if (k < T(0)) return {glm::vec<3, T>(T(0)), true};
  return {glm::refract(i, n, eta), false};
}

/// Exact reflectance of a smooth dielectric interface for unpolarised light: the mean of the
/// Fresnel equations' s and p reflectances,
///   Rs = ((n1 cos_i - n2 cos_t) / (n1 cos_i + n2 cos_t))^2,
///   Rp = ((n1 cos_t - n2 cos_i) / (n1 cos_t + n2 cos_i))^2,
/// with cos_t from Snell's law; 1 beyond the critical angle (sin^2 theta_t > 1, as refract()).
/// cos_i in [0, 1]; n1, n2 > 0. Equal indices give 0 (no interface), even at grazing.
template <typename T>
T fresnel(T cos_i, T n1, T n2) {
  if (n1 == n2) return T(0);
  const T eta = n1 / n2;
  const T sin2_t = eta * eta * (T(1) - cos_i * cos_i);
  if (sin2_t > T(1)) return T(1);
  const T cos_t = std::sqrt(T(1) - sin2_t);
  const T rs = (n1 * cos_i - n2 * cos_t) / (n1 * cos_i + n2 * cos_t);
  const T rp = (n1 * cos_t - n2 * cos_i) / (n1 * cos_t + n2 * cos_i);
  return T(0.5) * (rs * rs + rp * rp);
}

/// Schlick's approximation R0 + (1 - R0)(1 - c)^5 with R0 = ((n1 - n2) / (n1 + n2))^2.
/// c = cos_i when n1 <= n2; when n1 > n2 (leaving the denser medium) c = cos_t from Snell's
/// law, the customary choice that keeps the curve's shape right, and the result is 1 under
/// total internal reflection (sin^2 theta_t > 1), as fresnel(). cos_i in [0, 1]; n1, n2 > 0.
template <typename T>
T schlick(T cos_i, T n1, T n2) {
  T r0 = (n1 - n2) / (n1 + n2);
  r0 *= r0;
  T c = cos_i;
  if (n1 > n2) {
    const T eta = n1 / n2;
    const T sin2_t = eta * eta * (T(1) - cos_i * cos_i);
    if (sin2_t > T(1)) return T(1);
    c = std::sqrt(T(1) - sin2_t);
  }
  const T m = T(1) - c;
  return r0 + (T(1) - r0) * (m * m) * (m * m) * m;
}

/// A named index of refraction (the report's table).
struct IorPreset {
  const char* name;
  double value;
};

/// The presets, in the report's order.
inline constexpr IorPreset kIorPresets[] = {
    {"vacuum", 1.0}, {"air", 1.0003}, {"water", 1.3333}, {"glass", 1.5}, {"plastic", 1.5}, {"diamond", 2.417},
};

/// The preset called `name`; throws InvalidArgument listing the known names otherwise.
inline double ior_preset(std::string_view name) {
  std::string known;
  for (const IorPreset& preset : kIorPresets) {
    if (name == preset.name) return preset.value;
    known += known.empty() ? "" : ", ";
    known += preset.name;
  }
  throw InvalidArgument(concat("unknown index-of-refraction preset '", name, "'; expected one of ", known));
}

}  // namespace envmap
