#pragma once
/// A sphere map (OpenGL GL_SPHERE_MAP): an S x S image of a mirror ball seen by a viewer at
/// the origin of eye space looking down -z, stored like a photograph (t = 1 on the top row).
/// The map is view-dependent: it holds the rotation eye_from_world, and world direction d
/// reads at spheremap_st(eye_from_world * d) (mapping.h).

#include <memory>
#include <utility>

#include "envmap/environment/environment_map.h"
#include "envmap/environment/sampling.h"

namespace envmap {

class SphereMap final : public EnvironmentMap {
 public:
  /// A square image with 1..4 channels and a rotation (orthonormal, determinant +1, to 1e-4);
  /// identity = viewer looking down world -z with y up. Throws InvalidArgument otherwise.
  explicit SphereMap(Image image, const Mat3& eye_from_world = Mat3(1.0f));

  Layout layout() const override { return Layout::Sphere; }
  int mip_levels() const override { return m_texels->pyramid.levels(); }
  int channels() const override { return m_texels->image.channels(); }
  int size() const { return m_texels->image.width(); }
  /// The view in map space (to_world, environment_map.h, rotates the whole map on top of it).
  const Mat3& eye_from_world() const { return m_eye_from_world; }
  const Image& image() const { return m_texels->image; }
  /// Mip level l in [0, mip_levels()); built on first use (thread-safe).
  const Image& level(int l) const { return m_texels->pyramid.image(l); }

  /// 4/S everywhere (every texel of the disk covers 16/S^2 sr).
  float texel_angle() const override { return 4.0f / float(size()); }

 protected:
  void map_lod_into(const Vec3& dir, Filter filter, float lod, float* out) const override;
  void map_cone_into(const Vec3& dir, Filter filter, float cone_angle, float* out) const override;
  float map_texel_angle_at(const Vec3&) const override { return texel_angle(); }
  std::shared_ptr<EnvironmentMap> clone() const override { return std::make_shared<SphereMap>(*this); }

 private:
  template <int C>
  void sample_impl(const Vec3& dir, Filter filter, float lod, float* out) const;

  /// The image and its pyramid, shared by every transformed view of the map.
  struct Texels {
    explicit Texels(Image level0) : image(std::move(level0)) {}
    Image image;
    FlatPyramid pyramid{image};
  };
  std::shared_ptr<const Texels> m_texels;
  Mat3 m_eye_from_world;
};

/// Throws InvalidArgument naming `what` unless m is a rotation to 1e-4.
void check_rotation(const Mat3& m, const char* what);

}  // namespace envmap
