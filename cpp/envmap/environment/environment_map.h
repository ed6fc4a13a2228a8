#pragma once
/// Environment maps: radiance arriving from a direction, stored as a lat-long image, a cube
/// map or a sphere map. The conventions (which direction lands on which texel) are in
/// mapping.h; filtering (bilinear, seamless cube edges, mip pyramids) in sampling.h.
/// Concrete maps: lat_long_map.h, cube_map.h, flat_map.h (sphere, angular, fisheye, dual fisheye). Maps hold 1 to 4 channels; a
/// Color result reads 1- and 2-channel maps as grey and ignores a fourth channel.
/// Every map is immutable after construction and safe to sample from many threads at once
/// (mip levels are built once, on first need).

#include <array>
#include <cstddef>
#include <memory>
#include <optional>
#include <string>
#include <utility>

#include "envmap/core/name_table.h"
#include "envmap/core/types.h"
#include "envmap/image/image.h"
#include "envmap/image/image_source.h"

namespace envmap {

/// Area: the box average over the cone's texel footprint from summed-area tables (area_filter.h).
enum class Filter { Nearest, Bilinear, Trilinear, Area };
inline constexpr NameTable<Filter, 4> kFilterNames{"filter",
                                                   {{{"nearest", Filter::Nearest},
                                                     {"bilinear", Filter::Bilinear},
                                                     {"trilinear", Filter::Trilinear},
                                                     {"area", Filter::Area}}}};
/// True for the filters that read a lookup's cone angle (or lod): Trilinear and Area.
inline bool reads_footprint(Filter filter) { return filter == Filter::Trilinear || filter == Filter::Area; }
/// The kinds of map (not file layouts: map_io.h's FileLayout).
/// Angular, Fisheye and DualFisheye are flat projections like Sphere (flat_map.h).
enum class Layout { LatLong, Cube, Sphere, Angular, Fisheye, DualFisheye };
inline constexpr NameTable<Layout, 6> kLayoutNames{"map layout",
                                                   {{{"latlong", Layout::LatLong},
                                                     {"cube", Layout::Cube},
                                                     {"sphere", Layout::Sphere},
                                                     {"angular", Layout::Angular},
                                                     {"fisheye", Layout::Fisheye},
                                                     {"dual-fisheye", Layout::DualFisheye}}}};

/// kFilterNames.parse / .name, kLayoutNames.name (InvalidArgument in core/name_table.h's style).
inline Filter parse_filter(const std::string& name) { return kFilterNames.parse(name); }
inline const char* filter_name(Filter filter) { return kFilterNames.name(filter); }
inline const char* layout_name(Layout layout) { return kLayoutNames.name(layout); }

/// Most channels a map holds (RGBA).
constexpr int kMaxMapChannels = 4;

/// Directions as a structure of arrays: direction k is (x[k], y[k], z[k]).
struct DirectionArrays {
  const float* x;
  const float* y;
  const float* z;
};

/// What the per-direction `level` values of a batched lookup are: mip levels (sample_lod) or
/// cone angles (sample's cone_angle).
enum class LevelBy { Lod, Cone };

/// Directions a map's batched lookup handles at once (sample_batch splits larger batches).
constexpr std::size_t kLookupBatch = 256;

class LatLongMap;

/// Every map carries a rotation `to_world` (world_from_map; the map's own convention, as
/// mapping.h states it, holds in map space) and an intensity `scale`, applied at lookup without
/// resampling: radiance(d) = scale * map(map_from_world * d), scale multiplying the colour
/// channels (the first three, or the first of a 1- or 2-channel map; never alpha). The default is
/// the identity and 1, which skip the multiplies, so untransformed maps read bit-identically.
/// with_transform() makes a transformed view that shares the texels (no copy).
class EnvironmentMap {
 public:
  virtual ~EnvironmentMap() = default;
  virtual Layout layout() const = 0;

  /// Radiance from world direction `dir` (need not be unit; must be non-zero and finite —
  /// a zero or non-finite direction reads 0, never out of bounds).
  /// For Trilinear, the mip level is chosen from `cone_angle`: the full apex angle in radians
  /// of the cone of directions the lookup stands for (0 = the finest level), as
  /// lod = log2(cone_angle / texel angle at the looked-up texel) (texel angles: mapping.h).
  /// Nearest and Bilinear ignore it and read level 0. Area averages the map over the cone's
  /// footprint (area_filter.h; lat-long and cube maps only, see check_filter()).
  /// Not virtual: every map answers through map_cone_into().
  Color sample(const Vec3& dir, Filter filter, float cone_angle = 0.0f) const;
  /// As sample(), with an explicit mip level (fractional levels blend two levels; clamped to
  /// [0, mip_levels() - 1]). Nearest and Bilinear read the nearest / bilinear texels of
  /// level round-down(lod).
  Color sample_lod(const Vec3& dir, Filter filter, float lod) const;
  /// Throws InvalidArgument naming the filter and the layout if this map cannot be read with
  /// `filter` (Area needs a lat-long or cube map; flat projections reject it). Lookups with
  /// such a filter throw the same; callers check once up front.
  void check_filter(Filter filter) const;
  /// Number of mip levels (1 + floor(log2(max size))).
  virtual int mip_levels() const = 0;
  /// Builds the mip levels now (otherwise built on first need). A parallel loop calls it first:
  /// a build on first need runs on one thread while the others wait for it.
  virtual void build_mip_levels() const = 0;

  /// Channels per texel, 1..4.
  virtual int channels() const = 0;
  /// As sample_lod() / sample() (world direction, transform applied), writing all channels()
  /// values to out.
  void sample_lod_into(const Vec3& dir, Filter filter, float lod, float* out) const {
    map_lod_into(map_direction(dir), filter, lod, out);
    apply_scale(out);
  }
  void sample_cone_into(const Vec3& dir, Filter filter, float cone_angle, float* out) const {
    map_cone_into(map_direction(dir), filter, cone_angle, out);
    apply_scale(out);
  }
  /// Batched lookups, for renderers' packets and for conversions: direction k of `dirs` (world
  /// space) is read as sample_lod_into(d, filter, level[k]) (LevelBy::Lod) or
  /// sample_cone_into(d, filter, level[k]) (LevelBy::Cone), `level` null meaning 0 for all,
  /// writing channels() floats to out + k channels(). The same bits as those calls, for any
  /// count; a lat-long map computes the (u, v) of a batch vectorised (fast_latlong.h).
  void sample_batch(const DirectionArrays& dirs, std::size_t count, Filter filter, LevelBy by,
                    const float* level, float* out) const;
  /// Texel angle of level 0 in radians at world direction `dir` (see mapping.h), and its nominal
  /// value (lat-long 2 pi/W, cube 2/N at a face centre, sphere 4/S).
  float texel_angle_at(const Vec3& dir) const { return map_texel_angle_at(map_direction(dir)); }
  virtual float texel_angle() const = 0;

  /// world_from_map (a rotation), its inverse, and the intensity scale (finite, >= 0).
  const Mat3& to_world() const { return m_to_world; }
  const Mat3& map_from_world() const { return m_map_from_world; }
  float scale() const { return m_scale; }
  /// True when to_world is not exactly the identity / scale not exactly 1.
  bool rotated() const { return m_rotated; }
  bool scaled() const { return m_scaled; }
  /// map_from_world * dir, or dir itself (bit for bit) when the map is not rotated.
  Vec3 map_direction(const Vec3& dir) const { return m_rotated ? m_map_from_world * dir : dir; }
  /// The colour scaled by scale() (unchanged when scale is 1).
  Color scaled_color(const Color& c) const { return m_scaled ? c * m_scale : c; }
  /// A map of the same texels (shared, not copied) and source with this to_world and scale
  /// (replacing, not composing with, the present ones). Throws InvalidArgument naming
  /// "to_world" unless it is a rotation to 1e-4 (sphere_map.h's check_rotation) and "scale"
  /// unless it is finite and >= 0. The result is not yet shared: its maker may set_source().
  std::shared_ptr<EnvironmentMap> with_transform(const Mat3& to_world, float scale) const;

  /// This map as a LatLongMap, or null: lets a hot loop reach LatLongMap::sample_level0_rgb()
  /// (inline, no dispatch, transform applied) without RTTI. Only LatLongMap overrides it.
  virtual const LatLongMap* as_lat_long() const { return nullptr; }

  /// The file or built-in the map was made from, if its maker recorded it (set before the map is
  /// shared; scene_file/sources.h does), so the scene writer writes the map back by reference.
  const std::optional<ImageSource>& source() const { return m_source; }
  void set_source(std::optional<ImageSource> source) { m_source = std::move(source); }

 protected:
  EnvironmentMap() = default;
  EnvironmentMap(const EnvironmentMap&) = default;
  EnvironmentMap& operator=(const EnvironmentMap&) = delete;

  /// The lookups in map space (the map's own convention; no transform, no scale).
  virtual void map_lod_into(const Vec3& dir, Filter filter, float lod, float* out) const = 0;
  virtual void map_cone_into(const Vec3& dir, Filter filter, float cone_angle, float* out) const = 0;
  virtual float map_texel_angle_at(const Vec3& dir) const = 0;
  /// sample_batch in map space for count <= kLookupBatch; by default one map_*_into a direction.
  virtual void map_batch_into(const DirectionArrays& dirs, std::size_t count, Filter filter, LevelBy by,
                              const float* level, float* out) const;
  /// A copy sharing the texels (maps hold them through shared_ptr), for with_transform().
  virtual std::shared_ptr<EnvironmentMap> clone() const = 0;

  void apply_scale(float* out) const {
    if (!m_scaled) return;
    const int n = channels() >= 3 ? 3 : 1;
    for (int c = 0; c < n; ++c) out[c] *= m_scale;
  }

 private:
  std::optional<ImageSource> m_source;
  Mat3 m_to_world{1.0f};
  Mat3 m_map_from_world{1.0f};
  float m_scale = 1.0f;
  bool m_rotated = false;
  bool m_scaled = false;
};

/// A uniform environment of radiance `radiance` in every direction and at every mip level
/// (a 2 x 1 RGB lat-long map); white-furnace tests use it.
std::shared_ptr<const EnvironmentMap> make_constant_environment(const Color& radiance);

}  // namespace envmap
