#pragma once
/// Classic per-pixel environment mapping (docs/architecture.md, step 4): the primary ray's hit is shaded from
/// the environment map in the reflected / refracted direction, with no occlusion, no
/// inter-reflection and no second interface; Phong, Diffuse and Emissive surfaces are shaded
/// directly (per pixel) with the scene's light, and Phong / Diffuse also by the environment:
/// albedo E(n) / pi with E the SH9 irradiance of the map (sh_projection(), once per map) at the
/// shading normal, added after the texture stage. Misses show the environment (background).
///
/// Lookups along reflected / refracted lobes use the ray-cone spread of material/shading.h
/// (reflected_spread, refracted_spread) as the Trilinear cone angle, so a curved mirror reads a
/// coarser level instead of aliasing. RoughMirror / RoughGlass lobes use the split sum instead
/// (material/shading.h's split_sum(); the map prefiltered once, environment/prefilter.h's
/// prefiltered_environment()). Glass tints its transmitted lobe at every hit
/// (GlassTint::EveryInterface: the one interface stands for the whole passage).
///
/// shade_many() shades a tile's rays with their map reads batched (render/deferred_radiance.h):
/// the same bits as shade() one ray at a time.

#include <cstddef>
#include <cstdint>
#include <memory>
#include <optional>

#include "envmap/accel/embree_scene.h"
#include "envmap/core/rng.h"
#include "envmap/environment/lat_long_map.h"
#include "envmap/environment/prefilter.h"
#include "envmap/environment/sh_irradiance.h"
#include "envmap/scene/camera.h"
#include "envmap/render/deferred_radiance.h"
#include "envmap/render/options.h"
#include "envmap/render/render_profile.h"
#include "envmap/scene/scene.h"
#include "envmap/render/shaded_sample.h"

namespace envmap {

class EnvmapRenderer {
 public:
  /// Keeps references to its arguments, which must outlive it; builds the scene's exact
  /// Embree scene if needed.
  EnvmapRenderer(const Scene& scene, const Camera& camera, const RenderOptions& options);

  const EmbreeScene& accel() const { return m_accel; }
  /// Shades one primary ray with its closest hit (nullopt = miss). Thread-safe, no allocation.
  ShadedSample shade(const Ray& ray, const std::optional<Hit>& hit, const SampleKey& key = {}) const;
  /// out[p] = shade(rays[p], hits[p]) bit for bit for p < count, the lookups of misses and of
  /// specular lobes read in batches (EnvironmentMap::sample_batch). Thread-safe, no allocation.
  void shade_many(const Ray* rays, const std::optional<Hit>* hits, const SampleKey* keys, std::size_t count,
                  ShadedSample* out, RenderProfile* profile = nullptr) const;

 private:
  /// Shades a hit into `out`. With `deferred`, the lobes' map (probe) reads are queued there for
  /// `slot` (out is then that slot's sample) instead of read now; every term keeps its order.
  void shade_hit(const Ray& ray, const Hit& hit, ShadedSample& out, DeferredRadiance* deferred,
                 std::uint32_t slot) const;
  /// Shades a primary ray that hits nothing (the scene's environment; never the probe) into
  /// `out`, queued in `deferred` as shade_hit does.
  void shade_miss(const Ray& ray, ShadedSample& out, DeferredRadiance* deferred, std::uint32_t slot) const;
  Color environment(const Vec3& direction, float cone_angle) const;
  /// A secondary lookup from `point`: options.probe (parallax-corrected) if set, else environment().
  Color lookup(const Vec3& point, const Vec3& direction, float cone_angle) const;

  const Scene& m_scene;
  const Camera& m_camera;
  const RenderOptions& m_options;
  const EmbreeScene& m_accel;
  const EnvironmentMap& m_environment;
  const LatLongMap* m_latlong;  ///< m_environment.as_lat_long(): the inline lat-long fast path, or null
  Mat4 m_eye_from_world;
  float m_spread;
  std::shared_ptr<const ShCoeffs> m_sh;  ///< the map's SH9 radiance (scenes with Diffuse / Phong)
  std::shared_ptr<const PrefilteredMap> m_prefiltered;  ///< the GGX-prefiltered map (rough materials)
};

}  // namespace envmap
