#pragma once
/// Classic per-pixel environment mapping (docs/architecture.md, step 4): the primary ray's hit is shaded from
/// the environment map in the reflected / refracted direction, with no occlusion, no
/// inter-reflection and no second interface; Phong, Diffuse and Emissive surfaces are shaded
/// directly (per pixel) with the scene's light. Misses show the environment (background).
///
/// Ray cones (Akenine-Möller et al. 2019, "Texture level of detail strategies for real-time ray
/// tracing"): a primary ray stands for a cone of spread angle a = Camera::pixel_spread_angle();
/// at distance t its width is w = a t. Reflection off a surface of curvature k widens the cone's
/// spread to a + 2 k w (the normal turns by k w across the footprint, the reflection by twice
/// that); refraction into a medium with eta = n1/n2 widens it to a + |1 - eta| k w (the
/// small-angle deviation at normal incidence). That spread is the cone_angle of the Trilinear
/// lookup (Nearest and Bilinear ignore it), so a curved mirror reads a coarser level instead of
/// aliasing.

#include <optional>

#include "envmap/accel/embree_scene.h"
#include "envmap/environment/lat_long_map.h"
#include "envmap/scene/camera.h"
#include "envmap/render/options.h"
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
  ShadedSample shade(const Ray& ray, const std::optional<Hit>& hit) const;

 private:
  Color environment(const Vec3& direction, float cone_angle) const;
  /// A secondary lookup from `point`: options.probe (parallax-corrected) if set, else environment().
  Color lookup(const Vec3& point, const Vec3& direction, float cone_angle) const;

  const Scene& m_scene;
  const Camera& m_camera;
  const RenderOptions& m_options;
  const EmbreeScene& m_accel;
  const EnvironmentMap& m_environment;
  const LatLongMap* m_latlong;  ///< m_environment when it is a lat-long map (its inline fast path)
  Mat4 m_eye_from_world;
  float m_spread;
};

}  // namespace envmap
