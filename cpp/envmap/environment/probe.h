#pragma once
/// A reflection probe: an environment map captured at a point (capture.h), and how lookups from
/// elsewhere are corrected for parallax. The envmap mode reads it instead of the scene's
/// environment when RenderOptions::probe is set (envmap_renderer.h).
///
/// lookup_direction(p, d) — the direction to read the map in, for a ray leaving point p along d:
///   None:   d (the map is at infinity).
///   Box (Lagarde & Zanuttini 2012, "Local image-based lighting with parallax-corrected cube
///     maps"): the ray p + t d leaves the axis-aligned box [min, max] at
///     t = min over axes a with d_a != 0 of ((d_a > 0 ? max_a : min_a) - p_a) / d_a;
///     the direction is (p + t d) - at.
///   Sphere (Bjorke 2004, GPU Gems ch. 19): the exit point of p + t d (t >= 0) from the sphere
///     (centre c, radius r), t = -b + sqrt(b^2 - (|p - c|^2 - r^2)), b = d.(p - c), d unit;
///     the direction is (p + t d) - at.
/// Where p is outside the proxy (no exit intersection ahead), or the corrected direction is
/// zero (the exit point is the capture point), lookup_direction falls back to d.
/// Directions returned are not normalised (the maps normalise).

#include <memory>
#include <optional>
#include <string>
#include <utility>

#include "envmap/core/name_table.h"
#include "envmap/core/types.h"
#include "envmap/environment/environment_map.h"

namespace envmap {

enum class Parallax { None, Box, Sphere };
inline constexpr NameTable<Parallax, 3> kParallaxNames{
    "parallax", {{{"none", Parallax::None}, {"box", Parallax::Box}, {"sphere", Parallax::Sphere}}}};

/// kParallaxNames.parse / .name.
inline Parallax parse_parallax(const std::string& name) { return kParallaxNames.parse(name); }
inline const char* parallax_name(Parallax parallax) { return kParallaxNames.name(parallax); }

/// An axis-aligned box proxy: min < max on every axis, finite.
struct BoxProxy {
  Vec3 min{-1.0f};
  Vec3 max{1.0f};
};
/// A sphere proxy: finite centre, radius finite and > 0.
struct SphereProxy {
  Vec3 center{0.0f};
  float radius = 1.0f;
};

/// What a scene file's "probe" declares (docs/scene-format.md): the probe's point, parallax and
/// proxy, and how its map is captured (probe/capture.h; probe/probe_cache.h captures it).
struct ProbeDeclaration {
  Vec3 at{0.0f};
  /// Cube face size in texels, [1, kMaxCaptureSize] (probe/capture.h).
  int size = 128;
  Parallax parallax = Parallax::None;
  BoxProxy box;        ///< parallax Box
  SphereProxy sphere;  ///< parallax Sphere
  bool exclude_objects = true;
  int max_depth = 8;
  Filter filter = Filter::Bilinear;
  int spp = 1;
};

class Probe {
 public:
  /// No parallax correction. Throws InvalidArgument naming the field unless `map` is non-null
  /// and `at` finite.
  Probe(std::shared_ptr<const EnvironmentMap> map, const Vec3& at);
  /// Box / sphere parallax; also throws InvalidArgument ("probe proxy ...") for a degenerate
  /// or non-finite proxy.
  Probe(std::shared_ptr<const EnvironmentMap> map, const Vec3& at, const BoxProxy& box);
  Probe(std::shared_ptr<const EnvironmentMap> map, const Vec3& at, const SphereProxy& sphere);

  const std::shared_ptr<const EnvironmentMap>& map() const { return m_map; }
  const Vec3& at() const { return m_at; }
  Parallax parallax() const { return m_parallax; }
  /// The proxies (meaningful only for the matching parallax()).
  const BoxProxy& box() const { return m_box; }
  const SphereProxy& sphere() const { return m_sphere; }

  /// The declaration the probe was captured from, if a scene file declared it (set before the
  /// probe is shared, by probe_cache.h), so the scene writer can write it back; else nullopt.
  const std::optional<ProbeDeclaration>& declaration() const { return m_declaration; }
  void set_declaration(std::optional<ProbeDeclaration> declaration) {
    m_declaration = std::move(declaration);
  }

  /// The exit point of the ray point + t dir (t >= 0) from the proxy, as lookup_direction uses
  /// it (see the top of the file); nullopt without parallax, where `point` is outside the
  /// proxy, or `dir` is zero — where the lookup treats the map as infinitely far.
  std::optional<Vec3> proxy_exit(const Vec3& point, const Vec3& dir) const;
  /// See the top of the file. `dir` non-zero, finite.
  Vec3 lookup_direction(const Vec3& point, const Vec3& dir) const;
  /// map().sample(lookup_direction(point, dir), filter, cone_angle). Thread-safe.
  Color sample(const Vec3& point, const Vec3& dir, Filter filter, float cone_angle = 0.0f) const {
    return m_map->sample(lookup_direction(point, dir), filter, cone_angle);
  }

 private:
  std::shared_ptr<const EnvironmentMap> m_map;
  Vec3 m_at{0.0f};
  Parallax m_parallax = Parallax::None;
  BoxProxy m_box;
  SphereProxy m_sphere;
  std::optional<ProbeDeclaration> m_declaration;
};

}  // namespace envmap
