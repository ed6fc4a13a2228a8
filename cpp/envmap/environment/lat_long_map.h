#pragma once
/// A latitude-longitude (equirectangular) environment map: u = longitude across the width,
/// v = colatitude down the height, as mapping.h states (centre +z, top +y, u wraps, v clamps).
/// Lookups compute (u, v) with fast_latlong.h's polynomial atan2 (its error is measured there),
/// batches of them vectorised.

#include <cstddef>
#include <memory>
#include <utility>

#include "envmap/environment/area_filter.h"
#include "envmap/environment/environment_map.h"
#include "envmap/environment/fast_latlong.h"
#include "envmap/environment/sampling.h"
#include "envmap/image/finite.h"

namespace envmap {

class LatLongMap final : public EnvironmentMap {
 public:
  /// Any W x H >= 1 x 1 with 1..4 channels (W = 2H is the usual shape; others are stretched
  /// over the same (u, v) square). Throws InvalidArgument otherwise, and for NaN or infinite
  /// values unless `check` says they were just checked (finite.h).
  explicit LatLongMap(Image image, FiniteCheck check = FiniteCheck::Check);

  Layout layout() const override { return Layout::LatLong; }
  int mip_levels() const override { return m_texels->pyramid.levels(); }
  void build_mip_levels() const override { if (mip_levels() > 1) level(1); }
  int channels() const override { return m_texels->image.channels(); }
  int width() const { return m_texels->image.width(); }
  int height() const { return m_texels->image.height(); }
  /// Level 0 (the image as given).
  const Image& image() const { return m_texels->image; }
  /// Mip level l in [0, mip_levels()); builds the pyramid on first call (thread-safe).
  const Image& level(int l) const { return m_texels->pyramid.image(l); }

  /// sample_lod(dir, filter, 0) for a 3-channel map and filter Nearest or Bilinear, inline and
  /// without dispatch (the renderers' common case), to_world and scale applied; other maps or
  /// filters go the general way.
  Color sample_level0_rgb(const Vec3& world_dir, Filter filter) const {
    if (channels() != 3 || reads_footprint(filter)) return sample_lod(world_dir, filter, 0.0f);
    const Vec3 dir = map_direction(world_dir);
    if (!valid_direction(dir)) return Color(0.0f);
    const Vec2 uv = latlong_uv_fast(dir);
    const FlatLevel& img = m_texels->pyramid.level(0);
    const float x = uv.x * float(img.width), y = uv.y * float(img.height);
    float out[3];
    if (filter == Filter::Nearest) {
      nearest_flat<3, true>(img, x, y, out);
    } else {
      bilinear_flat<3, true>(img, x, y, out);
    }
    return scaled_color({out[0], out[1], out[2]});
  }
  /// 2 pi / W everywhere: a texel's height (its width at the equator). Near the poles texels
  /// narrow along u; choosing the level from their height keeps smooth content exact there
  /// (texel-space mips average wedges whose centroid leaves the pole), at the price of less
  /// filtering along parallels, which conversions make up by supersampling (convert.h).
  float texel_angle() const override { return 2.0f * kPi / float(width()); }
  const LatLongMap* as_lat_long() const override { return this; }

 protected:
  void map_lod_into(const Vec3& dir, Filter filter, float lod, float* out) const override;
  void map_cone_into(const Vec3& dir, Filter filter, float cone_angle, float* out) const override;
  float map_texel_angle_at(const Vec3&) const override { return texel_angle(); }
  void map_batch_into(const DirectionArrays& dirs, std::size_t count, Filter filter, LevelBy by,
                      const float* level, float* out) const override;
  std::shared_ptr<EnvironmentMap> clone() const override { return std::make_shared<LatLongMap>(*this); }

 private:
  /// The read at (u, v) (latlong_uv_fast of a valid direction) at mip level lod.
  template <int C>
  void sample_uv(Vec2 uv, Filter filter, float lod, float* out) const;
  /// The Area read at (u, v) for a cone of apex angle cone_angle (area_filter.h).
  template <int C>
  void area_uv(Vec2 uv, float cone_angle, float* out) const;
  template <int C>
  void batch_impl(const DirectionArrays& dirs, std::size_t count, Filter filter, LevelBy by, const float* level,
                  float* out) const;

  std::shared_ptr<const FlatTexels> m_texels;  ///< shared by every transformed view
  std::shared_ptr<const LazySummedAreaTable> m_area = std::make_shared<const LazySummedAreaTable>();  ///< likewise
};

}  // namespace envmap
