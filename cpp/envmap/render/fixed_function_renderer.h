#pragma once
/// What the report's OpenGL 1.x program did (docs/architecture.md, step 4), with a ray caster standing in for
/// the rasteriser: for the triangle a primary ray hits, the per-vertex quantities OpenGL
/// computes at its three vertices in eye space are interpolated with the hit's barycentrics
/// (for a pinhole camera the barycentrics of the 3-D hit point are exactly the
/// perspective-correct interpolation a rasteriser performs), then textured.
///
/// Per vertex (eye space: eye_from_world = Camera::eye_from_world(), the light's position
/// transformed by it, as glLightfv after gluLookAt):
/// - Phong / Diffuse: the lighting of lighting.h with GL's default non-local viewer
///   (v = (0, 0, 1)), clamped to [0, 1] as OpenGL clamps vertex colours; one-sided (no flip for
///   back faces, GL_LIGHT_MODEL_TWO_SIDE off); plus the environment's diffuse light
///   albedo E(n) / pi (SH9 irradiance of the map at the world-space vertex normal, as a
///   per-vertex irradiance attribute of a real-time renderer), interpolated, unclamped and
///   added after the texture stage.
/// - Phong texgen Sphere: (s, t) = sphere_map_texgen(vertex, normal); texgen None: the surface
///   mapping at the vertex (mesh uvs or texture_mapping.h at the object-space vertex);
///   texgen Reflection: the eye-space reflection vector, turned back to world space.
///   The fragment then reads the texture at the interpolated (s, t) (bilinear), or the
///   environment map in the interpolated reflection vector, and combines it with the
///   interpolated lit colour by texenv.
/// - Mirror: the interpolated reflection vector reads the environment map; times tint.
/// - Glass: interpolated reflection and refraction (eta = 1/ior) vectors and Fresnel
///   reflectance; F env(r) + (1 - F) tint env(t).
/// - Emissive: its colour. Misses show the environment in the primary direction.
/// Spheres are drawn as their tessellation (scene.h kFixedFunctionSphere*), with exact sphere
/// normals at the vertices. Environment lookups use the chosen filter with the primary pixel
/// cone (no ray-cone growth: the fixed-function pipeline knows no curvature).

#include <memory>
#include <optional>

#include "envmap/accel/embree_scene.h"
#include "envmap/core/rng.h"
#include "envmap/environment/sh_irradiance.h"
#include "envmap/scene/camera.h"
#include "envmap/render/options.h"
#include "envmap/scene/scene.h"
#include "envmap/render/shaded_sample.h"

namespace envmap {

class FixedFunctionRenderer {
 public:
  /// Keeps references to its arguments, which must outlive it; builds the scene's tessellated
  /// Embree scene if needed.
  FixedFunctionRenderer(const Scene& scene, const Camera& camera, const RenderOptions& options);

  const EmbreeScene& accel() const { return m_accel; }
  /// Shades one primary ray with its closest hit (nullopt = miss). Thread-safe, no allocation.
  ShadedSample shade(const Ray& ray, const std::optional<Hit>& hit, const SampleKey& key = {}) const;

 private:
  const Scene& m_scene;
  const RenderOptions& m_options;
  const EmbreeScene& m_accel;
  const EnvironmentMap& m_environment;
  Mat4 m_eye_from_world;
  Mat3 m_world_from_eye_rotation;
  Vec3 m_light_eye;
  float m_spread;
  std::shared_ptr<const ShCoeffs> m_sh;  ///< the map's SH9 radiance (scenes with Diffuse / Phong)
};

}  // namespace envmap
