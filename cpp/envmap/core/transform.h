#pragma once
/// Affine transforms that compose like OpenGL's matrix stack (glTranslate, glRotate, glScale).
///
/// Matrices are column-major GLM matrices acting on column vectors: p' = M * p. As on the
/// OpenGL stack, `translate(t) * rotate(a, axis) * scale(s)` scales first, then rotates, then
/// translates. Name results destination-from-source: `Mat4 world_from_object = ...`.
/// The templates work for float (Mat4) and double (glm::dmat4); the angle is in degrees.

#include <cmath>

#include "envmap/core/error.h"
#include "envmap/core/types.h"

namespace envmap {

/// glTranslate(v.x, v.y, v.z).
template <typename T>
glm::mat<4, 4, T> translate(const glm::vec<3, T>& v) {
  glm::mat<4, 4, T> m(T(1));
  m[3] = glm::vec<4, T>(v, T(1));
  return m;
}

/// glRotate(angle_degrees, axis): a counter-clockwise rotation by the angle about `axis` (seen
/// from the tip of the axis looking at the origin), right-handed. `axis` need not be unit; a
/// zero or non-finite axis throws InvalidArgument. The matrix is exactly glRotate's formula
/// (with c = cos, s = sin, (x, y, z) the unit axis):
///     | x²(1−c)+c   xy(1−c)−zs  xz(1−c)+ys |
///     | yx(1−c)+zs  y²(1−c)+c   yz(1−c)−xs |
///     | xz(1−c)−ys  yz(1−c)+xs  z²(1−c)+c  |
template <typename T>
glm::mat<4, 4, T> rotate(double angle_degrees, const glm::vec<3, T>& axis) {
  const double len = std::sqrt(double(axis.x) * axis.x + double(axis.y) * axis.y + double(axis.z) * axis.z);
  if (!(len > 0.0) || !std::isfinite(len) || !std::isfinite(angle_degrees)) {
    throw InvalidArgument(
        concat("rotate: axis must be a finite non-zero vector and the angle finite, got angle ",
               angle_degrees, " axis (", axis.x, ", ", axis.y, ", ", axis.z, ")"));
  }
  const double x = axis.x / len, y = axis.y / len, z = axis.z / len;
  const double a = angle_degrees * kPiD / 180.0, c = std::cos(a), s = std::sin(a), k = 1.0 - c;
  glm::mat<4, 4, T> m(T(1));
  // m[column][row]
  m[0][0] = T(x * x * k + c), m[1][0] = T(x * y * k - z * s), m[2][0] = T(x * z * k + y * s);
  m[0][1] = T(y * x * k + z * s), m[1][1] = T(y * y * k + c), m[2][1] = T(y * z * k - x * s);
  m[0][2] = T(x * z * k - y * s), m[1][2] = T(y * z * k + x * s), m[2][2] = T(z * z * k + c);
  return m;
}

/// glScale(v.x, v.y, v.z).
template <typename T>
glm::mat<4, 4, T> scale(const glm::vec<3, T>& v) {
  glm::mat<4, 4, T> m(T(1));
  m[0][0] = v.x, m[1][1] = v.y, m[2][2] = v.z;
  return m;
}

/// M * (p, 1), for points.
template <typename T>
glm::vec<3, T> transform_point(const glm::mat<4, 4, T>& m, const glm::vec<3, T>& p) {
  return glm::vec<3, T>(m * glm::vec<4, T>(p, T(1)));
}

/// M * (d, 0), for directions and tangents (not normalised).
template <typename T>
glm::vec<3, T> transform_vector(const glm::mat<4, 4, T>& m, const glm::vec<3, T>& d) {
  return glm::vec<3, T>(m * glm::vec<4, T>(d, T(0)));
}

/// The matrix that carries normals: the inverse transpose of M's upper-left 3x3 (normals then
/// need re-normalising). Throws InvalidArgument if M is singular.
template <typename T>
glm::mat<3, 3, T> normal_matrix(const glm::mat<4, 4, T>& m) {
  const glm::mat<3, 3, T> linear(m);
  const T det = glm::determinant(linear);
  if (!(std::abs(det) > T(0)) || !std::isfinite(det)) {
    throw InvalidArgument(
        concat("transform is singular (determinant ", det, "); normals cannot be transformed"));
  }
  return glm::transpose(glm::inverse(linear));
}

}  // namespace envmap
