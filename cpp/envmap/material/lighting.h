#pragma once
/// The OpenGL 1.x fixed-function lighting equation for one positional light (no attenuation,
/// no emission, global ambient GL_LIGHT_MODEL_AMBIENT taken as 0, single colour: the specular
/// term is added before texturing, as GL_SINGLE_COLOR):
///   C = Ka La + Kd Ld max(n.l, 0) + [n.l > 0] Ks Ls max(n.h, 0)^shininess,
///   l = unit vector to the light, h = normalize(l + v), v = unit vector to the viewer.
/// Any space works as long as every argument is in it; the fixed-function renderer uses eye
/// space like OpenGL, with GL's default non-local viewer (v = (0, 0, 1) in eye space); the
/// envmap renderer uses world space with the true direction to the eye (a local viewer).

#include <cmath>

#include "envmap/core/types.h"
#include "envmap/material/material.h"

namespace envmap {

/// Reflectances of the equation: Ka = Kd = `ambient_diffuse` (GL_AMBIENT_AND_DIFFUSE).
struct LitSurface {
  Color ambient_diffuse{0.8f};
  Color specular{0.0f};
  float shininess = 0.0f;
};

/// C as above, unclamped. `light_position` in the same space as `position`; `normal`,
/// `to_viewer` unit.
inline Color fixed_function_lighting(const LitSurface& s, const Light& light, const Vec3& light_position,
                                     const Vec3& position, const Vec3& normal, const Vec3& to_viewer) {
  Color c = s.ambient_diffuse * light.ambient;
  const Vec3 to_light = light_position - position;
  const float distance = glm::length(to_light);
  if (!(distance > 0.0f)) return c;
  const Vec3 l = to_light / distance;
  const float n_dot_l = glm::dot(normal, l);
  if (n_dot_l <= 0.0f) return c;
  c += s.ambient_diffuse * light.diffuse * n_dot_l;
  const Vec3 h = glm::normalize(l + to_viewer);
  const float n_dot_h = glm::max(glm::dot(normal, h), 0.0f);
  return c + s.specular * light.specular * std::pow(n_dot_h, s.shininess);
}

}  // namespace envmap
