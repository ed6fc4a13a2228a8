#pragma once
/// A pinhole camera like gluLookAt + gluPerspective.
///
/// Frame: back = normalize(eye - target), right = normalize(up x back), true_up = back x right
/// (right-handed; the camera looks down its -z = -back). Pixel (i, j): column i from the left,
/// row j from the top. A sample at continuous image position (px, py) in pixels (pixel (i, j)
/// covers [i, i+1) x [j, j+1), its centre is (i + 0.5, j + 0.5)) has the unit direction
///   normalize(x * right + y * true_up - back),
///   x = (2 px / W - 1) * tan(fov_y / 2) * W / H,   y = (1 - 2 py / H) * tan(fov_y / 2),
/// and originates at the eye. At spp = 1 the sample is the pixel centre.

#include <cstddef>

#include "envmap/core/simd_path.h"
#include "envmap/core/types.h"
#include "envmap/geometry/ray.h"

namespace envmap {

/// The unit direction of the sample at (px, py) (see the top) of a W x H camera with frame
/// (right, true_up, back): Camera::ray_at's, and row_directions' lane by lane.
inline Vec3 pixel_direction(float px, float py, int width, int height, float tan_half_fov, const Vec3& right,
                            const Vec3& true_up, const Vec3& back) {
  const float aspect = float(width) / float(height);
  const float x = (2.0f * px / float(width) - 1.0f) * tan_half_fov * aspect;
  const float y = (1.0f - 2.0f * py / float(height)) * tan_half_fov;
  return glm::normalize(x * right + y * true_up - back);
}

class Camera {
 public:
  /// Throws InvalidArgument (naming the argument and value) unless eye, target, up are finite,
  /// eye != target, up is non-zero and not parallel to target - eye, fov_y_degrees (full vertical
  /// angle, degrees) is in (0, 180), and width, height are in [1, 65536].
  static Camera look_at(const Vec3& eye, const Vec3& target, const Vec3& up, float fov_y_degrees, int width,
                        int height);

  int width() const { return m_width; }
  int height() const { return m_height; }
  float fov_y_degrees() const { return m_fov_y_degrees; }
  const Vec3& eye() const { return m_eye; }
  const Vec3& target() const { return m_target; }
  /// The up vector as given to look_at (not orthogonalised).
  const Vec3& up() const { return m_up; }
  /// The orthonormal frame (see top of file).
  const Vec3& right() const { return m_right; }
  const Vec3& true_up() const { return m_true_up; }
  const Vec3& back() const { return m_back; }

  /// The primary ray through continuous image position (px, py) in pixels; t_min = 0.
  /// (Inline: per-pixel callers; the render's tiles take a row at a time, row_directions().)
  Ray ray_at(float px, float py) const {
    Ray ray;
    ray.origin = m_eye;
    ray.direction = pixel_direction(px, py, m_width, m_height, m_tan_half_fov, m_right, m_true_up, m_back);
    return ray;
  }
  /// The directions of ray_at(float(x0 + k) + offset_x, py), k < count, into (dx, dy, dz)[k]: a
  /// run of a row's samples, the same bits, vectorised (`path` as core/simd_path.h).
  void row_directions(int x0, float offset_x, float py, std::size_t count, float* dx, float* dy, float* dz,
                      SimdPath path = best_simd_path()) const;
  /// The ray of sample `k` of `spp` in pixel (i, j): at (i, j) + sample_offset(k, spp).
  Ray ray(int i, int j, int k, int spp) const {
    if (spp == 1) return ray_at(float(i) + 0.5f, float(j) + 0.5f);
    const Vec2 offset = sample_offset(k, spp);
    return ray_at(float(i) + offset.x, float(j) + offset.y);
  }
  /// Offset in [0, 1)^2 of sample k of spp within a pixel: a fixed stratified (shifted
  /// Hammersley) pattern x = (k + 0.5) / spp, y = frac(radical_inverse_base2(k) + 0.5 / spp);
  /// spp = 1 gives the centre (0.5, 0.5). Identical for every pixel and thread count.
  static Vec2 sample_offset(int k, int spp);

  /// The OpenGL view matrix (gluLookAt): eye space has the eye at the origin looking down -z,
  /// x = right, y = true_up. A rigid transform, so it maps normals like directions.
  Mat4 eye_from_world() const;
  /// Angle in radians subtended by one pixel at the image centre: 2 atan(tan(fov_y/2) / H) —
  /// the spread angle of primary ray cones (Akenine-Möller et al. 2019).
  float pixel_spread_angle() const;

 private:
  Vec3 m_eye{0.0f}, m_target{0.0f, 0.0f, -1.0f}, m_up{0.0f, 1.0f, 0.0f};
  Vec3 m_right{1.0f, 0.0f, 0.0f}, m_true_up{0.0f, 1.0f, 0.0f}, m_back{0.0f, 0.0f, 1.0f};
  float m_fov_y_degrees = 45.0f;
  float m_tan_half_fov = 0.41421356f;
  int m_width = 1, m_height = 1;
};

}  // namespace envmap
