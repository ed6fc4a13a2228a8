#include "envmap/scene/camera.h"

#include <cmath>
#include <cstddef>
#include <cstdint>

#include "envmap/core/error.h"

namespace envmap {
namespace {

bool finite(const Vec3& v) { return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z); }

// Van der Corput radical inverse in base 2 of k, in [0, 1).
float radical_inverse_base2(std::uint32_t k) {
  k = (k << 16) | (k >> 16);
  k = ((k & 0x00ff00ffu) << 8) | ((k & 0xff00ff00u) >> 8);
  k = ((k & 0x0f0f0f0fu) << 4) | ((k & 0xf0f0f0f0u) >> 4);
  k = ((k & 0x33333333u) << 2) | ((k & 0xccccccccu) >> 2);
  k = ((k & 0x55555555u) << 1) | ((k & 0xaaaaaaaau) >> 1);
  return float(double(k) * (1.0 / 4294967296.0));
}

// row_directions' loop: pixel_direction() inlined, over the run's samples. GCC vectorises it
// (-fopt-info-vec), 4 wide for the baseline and 8 wide for AVX2; the frame comes in as values,
// so no store to the outputs can change it.
__attribute__((always_inline)) inline void row_loop(int x0, float offset_x, float py, std::size_t count, int width,
                                                    int height, float tan_half_fov, Vec3 right, Vec3 true_up,
                                                    Vec3 back, float* __restrict dx, float* __restrict dy,
                                                    float* __restrict dz) {
  for (std::size_t k = 0; k < count; ++k) {
    const float px = float(x0 + int(k)) + offset_x;
    const Vec3 d = pixel_direction(px, py, width, height, tan_half_fov, right, true_up, back);
    dx[k] = d.x;
    dy[k] = d.y;
    dz[k] = d.z;
  }
}

void row_baseline(int x0, float offset_x, float py, std::size_t count, int width, int height, float tan_half_fov,
                  Vec3 right, Vec3 true_up, Vec3 back, float* dx, float* dy, float* dz) {
  row_loop(x0, offset_x, py, count, width, height, tan_half_fov, right, true_up, back, dx, dy, dz);
}

ENVMAP_TARGET_AVX2 void row_avx2(int x0, float offset_x, float py, std::size_t count, int width, int height,
                                 float tan_half_fov, Vec3 right, Vec3 true_up, Vec3 back, float* dx, float* dy,
                                 float* dz) {
  row_loop(x0, offset_x, py, count, width, height, tan_half_fov, right, true_up, back, dx, dy, dz);
}

}  // namespace

void Camera::row_directions(int x0, float offset_x, float py, std::size_t count, float* dx, float* dy, float* dz,
                            SimdPath path) const {
  (runs_avx2(path) ? row_avx2 : row_baseline)(x0, offset_x, py, count, m_width, m_height, m_tan_half_fov, m_right,
                                               m_true_up, m_back, dx, dy, dz);
}

Camera Camera::look_at(const Vec3& eye, const Vec3& target, const Vec3& up, float fov_y_degrees, int width,
                       int height) {
  if (!finite(eye)) throw InvalidArgument("camera eye must be finite");
  if (!finite(target)) throw InvalidArgument("camera target must be finite");
  if (!finite(up)) throw InvalidArgument("camera up must be finite");
  if (!(fov_y_degrees > 0.0f && fov_y_degrees < 180.0f)) {
    throw InvalidArgument(concat("camera fov_y must be in (0, 180) degrees, got ", fov_y_degrees));
  }
  if (width < 1 || width > 65536)
    throw InvalidArgument(concat("camera width must be in [1, 65536], got ", width));
  if (height < 1 || height > 65536) {
    throw InvalidArgument(concat("camera height must be in [1, 65536], got ", height));
  }
  const Vec3 view = eye - target;
  const float view_length = glm::length(view);
  if (!(view_length > 0.0f)) throw InvalidArgument("camera eye and target must differ");
  const float up_length = glm::length(up);
  if (!(up_length > 0.0f)) throw InvalidArgument("camera up must be a non-zero vector");
  Camera c;
  c.m_eye = eye;
  c.m_target = target;
  c.m_up = up;
  c.m_back = view / view_length;
  const Vec3 side = glm::cross(up / up_length, c.m_back);
  // |sin| of the angle between up and the view direction; below ~1e-4 the frame is meaningless.
  if (!(glm::length(side) > 1e-4f)) throw InvalidArgument("camera up must not be parallel to target - eye");
  c.m_right = glm::normalize(side);
  c.m_true_up = glm::cross(c.m_back, c.m_right);
  c.m_fov_y_degrees = fov_y_degrees;
  c.m_tan_half_fov = float(std::tan(double(fov_y_degrees) * kPiD / 360.0));
  c.m_width = width;
  c.m_height = height;
  return c;
}

Vec2 Camera::sample_offset(int k, int spp) {
  const float x = (float(k) + 0.5f) / float(spp);
  float y = radical_inverse_base2(std::uint32_t(k)) + 0.5f / float(spp);
  if (y >= 1.0f) y -= 1.0f;
  return {x, y};
}

Mat4 Camera::eye_from_world() const {
  Mat4 m(1.0f);  // rows are right, true_up, back; column 3 moves the eye to the origin
  for (int c = 0; c < 3; ++c) {
    m[c][0] = m_right[c];
    m[c][1] = m_true_up[c];
    m[c][2] = m_back[c];
  }
  m[3][0] = -glm::dot(m_right, m_eye);
  m[3][1] = -glm::dot(m_true_up, m_eye);
  m[3][2] = -glm::dot(m_back, m_eye);
  return m;
}

float Camera::pixel_spread_angle() const { return 2.0f * std::atan(m_tan_half_fov / float(m_height)); }

}  // namespace envmap
