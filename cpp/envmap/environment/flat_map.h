#pragma once
/// Flat-projection maps: one image addressed by a direction -> (s, t) projection of mapping.h,
/// sampled directly (no resampling at load) with clamped addressing and a mip pyramid.
///   sphere        S x S   OpenGL GL_SPHERE_MAP, view-dependent: world d reads at
///                         spheremap_st(eye_from_world * d)
///   angular       S x S   Debevec's light-probe angular map (angular_st)
///   fisheye       S x S   one equidistant lens along +z of field of view `fov`; directions
///                         beyond it read their mirror image in the lens plane, (a, b, |c|)
///   dual-fisheye  2N x N  front lens (+z) in the left N x N square, back lens (-z) in the
///                         right; each direction reads the lens whose axis is nearer
/// All are stored like photographs (t = 1 on the top row). FlatMap holds the code they share;
/// each kind is a FlatMap with its projection (FlatProjection) fixed at construction.

#include <memory>
#include <utility>

#include "envmap/environment/environment_map.h"
#include "envmap/environment/sampling.h"
#include "envmap/image/finite.h"

namespace envmap {

/// A flat projection: which one, and its parameters.
struct FlatProjection {
  Layout kind = Layout::Sphere;  ///< Sphere, Angular, Fisheye or DualFisheye
  float fov = kPi;               ///< fisheye and dual fisheye: full field of view in radians
  Mat3 eye_from_world{1.0f};     ///< sphere map: the view (a rotation)

  /// Image coordinates (x / W, y / H, rows top-down) that world direction d reads.
  Vec2 image_xy(const Vec3& d) const;
  /// World direction at image coordinates (x / W, y / H) (conversions write every texel:
  /// outside a disk, the rim's or the extrapolated lens direction).
  Vec3 dir(const Vec2& xy) const;
  /// Nominal texel angle of an image `height` texels high: sphere 4/S, angular 2 pi/S,
  /// fisheye fov/S, dual fisheye fov/N.
  float texel_angle(int height) const;
  /// Image width for a height: 2N for the dual fisheye, else the height.
  int width_for(int height) const { return kind == Layout::DualFisheye ? 2 * height : height; }
};

class FlatMap : public EnvironmentMap {
 public:
  /// An image of the projection's shape (square, or 2N x N for the dual fisheye) with 1..4
  /// finite channels; a fisheye fov in (0, 2 pi], a sphere view a rotation. Throws InvalidArgument
  /// (for NaN or infinite values unless `check` says they were just checked: finite.h).
  FlatMap(Image image, const FlatProjection& projection, FiniteCheck check = FiniteCheck::Check);

  Layout layout() const override { return m_projection.kind; }
  int mip_levels() const override { return m_texels->pyramid.levels(); }
  void build_mip_levels() const override { if (mip_levels() > 1) level(1); }
  int channels() const override { return m_texels->image.channels(); }
  /// The image's height (S, or N of the dual fisheye).
  int size() const { return m_texels->image.height(); }
  /// The projection in map space (to_world, environment_map.h, rotates the whole map on top).
  const FlatProjection& projection() const { return m_projection; }
  const Image& image() const { return m_texels->image; }
  /// Mip level l in [0, mip_levels()); built on first use (thread-safe).
  const Image& level(int l) const { return m_texels->pyramid.image(l); }

  float texel_angle() const override { return m_projection.texel_angle(size()); }

 protected:
  void map_lod_into(const Vec3& dir, Filter filter, float lod, float* out) const override;
  void map_cone_into(const Vec3& dir, Filter filter, float cone_angle, float* out) const override;
  float map_texel_angle_at(const Vec3&) const override { return texel_angle(); }

 private:
  template <int C>
  void sample_impl(const Vec3& dir, Filter filter, float lod, float* out) const;

  std::shared_ptr<const FlatTexels> m_texels;  ///< shared by every transformed view
  FlatProjection m_projection;
};

class SphereMap final : public FlatMap {
 public:
  /// A square image and the rotation eye_from_world (identity = looking down world -z, y up).
  explicit SphereMap(Image image, const Mat3& eye_from_world = Mat3(1.0f),
                     FiniteCheck check = FiniteCheck::Check);
  const Mat3& eye_from_world() const { return projection().eye_from_world; }

 protected:
  std::shared_ptr<EnvironmentMap> clone() const override { return std::make_shared<SphereMap>(*this); }
};

class AngularMap final : public FlatMap {
 public:
  explicit AngularMap(Image image, FiniteCheck check = FiniteCheck::Check);

 protected:
  std::shared_ptr<EnvironmentMap> clone() const override { return std::make_shared<AngularMap>(*this); }
};

class FisheyeMap final : public FlatMap {
 public:
  /// A square image of an equidistant lens of full field of view `fov` radians.
  FisheyeMap(Image image, float fov, FiniteCheck check = FiniteCheck::Check);
  float fov() const { return projection().fov; }

 protected:
  std::shared_ptr<EnvironmentMap> clone() const override { return std::make_shared<FisheyeMap>(*this); }
};

class DualFisheyeMap final : public FlatMap {
 public:
  /// A 2N x N image of two lenses of full field of view `fov` radians each.
  DualFisheyeMap(Image image, float fov, FiniteCheck check = FiniteCheck::Check);
  float fov() const { return projection().fov; }

 protected:
  std::shared_ptr<EnvironmentMap> clone() const override { return std::make_shared<DualFisheyeMap>(*this); }
};

/// The flat map of `projection` holding `image` (the concrete class of its kind).
std::shared_ptr<FlatMap> make_flat_map(Image image, const FlatProjection& projection,
                                       FiniteCheck check = FiniteCheck::Check);

/// Throws InvalidArgument naming `what` unless m is a rotation to 1e-4.
void check_rotation(const Mat3& m, const char* what);

}  // namespace envmap
