#pragma once
/// The one place GLM is configured and the project's vector names are defined.
/// Rendering arithmetic is single precision (float); the direction-maths API is templated
/// so Python callers passing float64 arrays get double precision end to end.

#include <glm/glm.hpp>
#include <glm/gtc/matrix_transform.hpp>

#include <cstddef>
#include <cstdint>

namespace envmap {

using Vec2 = glm::vec2;
using Vec3 = glm::vec3;
using Vec4 = glm::vec4;
using Mat3 = glm::mat3;
using Mat4 = glm::mat4;
using DVec2 = glm::dvec2;
using DVec3 = glm::dvec3;
using IVec2 = glm::ivec2;
using IVec3 = glm::ivec3;
/// Linear (not sRGB) RGB radiance or reflectance.
using Color = glm::vec3;

template <typename T>
constexpr T kPiT = T(3.141592653589793238462643383279502884L);
constexpr float kPi = kPiT<float>;
constexpr double kPiD = kPiT<double>;

}  // namespace envmap
