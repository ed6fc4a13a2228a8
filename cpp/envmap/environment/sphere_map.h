#pragma once
/// A sphere map (OpenGL GL_SPHERE_MAP): an S x S image of a mirror ball seen by a viewer at
/// the origin of eye space looking down -z, stored like a photograph (t = 1 on the top row).
/// The map is view-dependent: it holds the rotation eye_from_world, and world direction d
/// reads at spheremap_st(eye_from_world * d) (mapping.h).

#include "envmap/environment/environment_map.h"
#include "envmap/environment/sampling.h"

namespace envmap {

class SphereMap final : public EnvironmentMap {
 public:
  /// A square image with 1..4 channels and a rotation (orthonormal, determinant +1, to 1e-4);
  /// identity = viewer looking down world -z with y up. Throws InvalidArgument otherwise.
  explicit SphereMap(Image image, const Mat3& eye_from_world = Mat3(1.0f));

  Layout layout() const override { return Layout::Sphere; }
  int mip_levels() const override { return m_pyramid.levels(); }
  int channels() const override { return m_image.channels(); }
  int size() const { return m_image.width(); }
  const Mat3& eye_from_world() const { return m_eye_from_world; }
  const Image& image() const { return m_image; }
  /// Mip level l in [0, mip_levels()); built on first use (thread-safe).
  const Image& level(int l) const { return m_pyramid.image(l); }

  void sample_lod_into(const Vec3& dir, Filter filter, float lod, float* out) const override;
  void sample_cone_into(const Vec3& dir, Filter filter, float cone_angle, float* out) const override;
  /// 4/S everywhere (every texel of the disk covers 16/S^2 sr).
  float texel_angle_at(const Vec3&) const override { return texel_angle(); }
  float texel_angle() const override { return 4.0f / float(m_image.width()); }

 private:
  template <int C>
  void sample_impl(const Vec3& dir, Filter filter, float lod, float* out) const;

  Image m_image;
  Mat3 m_eye_from_world;
  FlatPyramid m_pyramid{m_image};
};

/// Throws InvalidArgument naming `what` unless m is a rotation to 1e-4.
void check_rotation(const Mat3& m, const char* what);

}  // namespace envmap
