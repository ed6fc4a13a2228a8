#include "envmap/material/texture_mapping.h"

#include <cmath>

#include "envmap/core/error.h"

namespace envmap {
namespace {

constexpr float kTwoPi = 2.0f * kPi;

void require(bool ok, const char* field, float value, const char* expected) {
  if (!ok) throw InvalidArgument(concat("texture mapping: ", field, " = ", value, "; expected ", expected));
}

// atan2 returns (-pi, pi]; adding 2 pi to a tiny negative angle rounds to exactly 2 pi in
// float, so the wrap is done on u and u == 1 is folded back to 0 to keep u in [0, 1).
float azimuth_fraction(const Vec3& p) {
  float u = std::atan2(p.y, p.x) / kTwoPi;
  if (u < 0.0f) u += 1.0f;
  return u >= 1.0f ? 0.0f : u;
}

float unit_coordinate(float p, float lower, float upper) {
  return upper > lower ? (p - lower) / (upper - lower) : 0.5f;
}

}  // namespace

void validate(const CylindricalMapping& m) {
  require(std::isfinite(m.z_min), "z_min", m.z_min, "a finite number");
  require(std::isfinite(m.height) && m.height > 0.0f, "height", m.height, "a finite number > 0");
}

void validate(const SphericalMapping& m) {
  require(std::isfinite(m.theta_min), "theta_min", m.theta_min, "a finite angle in radians");
  require(std::isfinite(m.theta_max) && m.theta_max > m.theta_min && m.theta_max - m.theta_min <= kTwoPi * (1.0f + 1e-6f),
          "theta_max", m.theta_max, "theta_min < theta_max <= theta_min + 2 pi");
  require(m.phi_min >= 0.0f && m.phi_min < kPi, "phi_min", m.phi_min, "0 <= phi_min < pi");
  // pi is not exactly representable; allow the float nearest to it and a rounding step more.
  require(m.phi_max > m.phi_min && m.phi_max <= kPi * (1.0f + 1e-6f), "phi_max", m.phi_max, "phi_min < phi_max <= pi");
}

void validate(const CubicMapping& m) {
  for (int k = 0; k < 3; ++k) {
    const char* lower_names[] = {"lower.x", "lower.y", "lower.z"};
    const char* upper_names[] = {"upper.x", "upper.y", "upper.z"};
    require(std::isfinite(m.lower[k]), lower_names[k], m.lower[k], "a finite number");
    require(std::isfinite(m.upper[k]) && m.upper[k] >= m.lower[k], upper_names[k], m.upper[k],
            "a finite number >= the lower corner");
  }
}

Vec2 cylindrical_uv(const Vec3& p, const CylindricalMapping& m) {
  return {azimuth_fraction(p), (p.z - m.z_min) / m.height};
}

Vec2 spherical_uv(const Vec3& p, const SphericalMapping& m) {
  // atan2 form of the polar angle: accurate near the poles (acos is not) and 0 at the origin.
  const float phi = std::atan2(std::hypot(p.x, p.y), p.z);
  // Whole turns of (theta - theta_min), in [0, 1), folded as in azimuth_fraction.
  float turns = azimuth_fraction(p) - m.theta_min / kTwoPi;
  turns -= std::floor(turns);
  if (turns >= 1.0f) turns = 0.0f;
  return {turns * kTwoPi / (m.theta_max - m.theta_min), (phi - m.phi_min) / (m.phi_max - m.phi_min)};
}

int cubic_face(const Vec3& n) {
  const Vec3 a = glm::abs(n);
  if (a.z >= a.y && a.z >= a.x) return n.z >= 0.0f ? 4 : 5;
  if (a.y >= a.x) return n.y >= 0.0f ? 2 : 3;
  return n.x >= 0.0f ? 0 : 1;
}

Vec2 cubic_uv(const Vec3& p, const Vec3& n, const CubicMapping& m) {
  const Vec3 q{unit_coordinate(p.x, m.lower.x, m.upper.x), unit_coordinate(p.y, m.lower.y, m.upper.y),
               unit_coordinate(p.z, m.lower.z, m.upper.z)};
  switch (cubic_face(n)) {
    case 0: return {q.y, q.z};
    case 1: return {1.0f - q.y, q.z};
    case 2: return {1.0f - q.x, q.z};
    case 3: return {q.x, q.z};
    case 4: return {q.x, q.y};
    default: return {1.0f - q.x, q.y};
  }
}

}  // namespace envmap
