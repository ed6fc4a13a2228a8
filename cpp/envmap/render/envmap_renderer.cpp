#include "envmap/render/envmap_renderer.h"

#include <cstddef>
#include <cstdint>
#include <optional>
#include <variant>

#include "envmap/environment/prefilter.h"
#include "envmap/environment/sh_irradiance.h"
#include "envmap/material/lighting.h"
#include "envmap/material/shading.h"
#include "envmap/scene/surface.h"

namespace envmap {

EnvmapRenderer::EnvmapRenderer(const Scene& scene, const Camera& camera, const RenderOptions& options)
    : m_scene(scene),
      m_camera(camera),
      m_options(options),
      m_accel(scene.embree_scene(false)),
      m_environment(*scene.environment()),
      m_latlong(m_environment.as_lat_long()),
      m_eye_from_world(camera.eye_from_world()),
      m_spread(camera.pixel_spread_angle()) {
  for (const SceneObject& object : scene.objects()) {
    if (is_lit(object.material)) m_sh = sh_projection(scene.environment());
    const auto* rm = std::get_if<RoughMirror>(&object.material);
    const auto* rg = std::get_if<RoughGlass>(&object.material);
    // Rough lobes read the prefiltered map of what lookups read: the probe's map if there is
    // one (its lookups parallax-corrected first, as Lagarde & Zanuttini 2012 do), else the scene's.
    if (((rm && rm->alpha > 0.0f) || (rg && rg->alpha > 0.0f)) && !m_prefiltered)
      m_prefiltered = prefiltered_environment(options.probe ? options.probe->map() : scene.environment());
  }
}

Color EnvmapRenderer::environment(const Vec3& direction, float cone_angle) const {
  // Nearest and Bilinear read level 0 whatever the cone (environment_map.h): the inline path.
  if (m_latlong && !reads_footprint(m_options.filter))
    return m_latlong->sample_level0_rgb(direction, m_options.filter);
  return m_environment.sample(direction, m_options.filter, cone_angle);
}

Color EnvmapRenderer::lookup(const Vec3& point, const Vec3& direction, float cone_angle) const {
  if (m_options.probe) return m_options.probe->sample(point, direction, m_options.filter, cone_angle);
  return environment(direction, cone_angle);
}

// Deterministic: the sample key (for the ray tracer's random choices) is not needed.
ShadedSample EnvmapRenderer::shade(const Ray& ray, const std::optional<Hit>& hit, const SampleKey&) const {
  ShadedSample out;
  if (hit) {
    shade_hit(ray, *hit, out, nullptr, 0);
  } else {
    shade_miss(ray, out, nullptr, 0);
  }
  return out;
}

void EnvmapRenderer::shade_many(const Ray* rays, const std::optional<Hit>* hits, const SampleKey*, std::size_t count,
                                ShadedSample* out, RenderProfile* profile) const {
  // Lobes read the probe's map if there is one (misses then read the scene's at once: shade_miss).
  const EnvironmentMap& lobe_map = m_options.probe ? *m_options.probe->map() : m_environment;
  DeferredRadiance deferred(lobe_map, m_options.filter, out, profile);
  for (std::size_t p = 0; p < count; ++p) {
    out[p] = ShadedSample{};
    const std::uint32_t slot = std::uint32_t(p);
    if (hits[p]) {
      shade_hit(rays[p], *hits[p], out[p], &deferred, slot);
    } else {
      shade_miss(rays[p], out[p], &deferred, slot);
    }
  }
  deferred.flush();
}

void EnvmapRenderer::shade_miss(const Ray& ray, ShadedSample& out, DeferredRadiance* deferred,
                                std::uint32_t slot) const {
  const Vec3& d = ray.direction;
  out.direction = d;
  // The deferred queue reads the lobes' map, the probe's when there is one: then read at once.
  if (!deferred || m_options.probe) {
    out.color = environment(d, m_spread);
    return;
  }
  // -0 + x is x for every x (+0 + -0 would be +0) and 1 * x is x: the direct read's bits.
  out.color = Color(-0.0f);
  deferred->add_lookup(slot, Color(1.0f), d, m_spread, false, 1.0f);
}

void EnvmapRenderer::shade_hit(const Ray& ray, const Hit& hit, ShadedSample& out, DeferredRadiance* deferred,
                               std::uint32_t slot) const {
  const Vec3& d = ray.direction;
  const SceneObject& object = m_scene.objects()[hit.geometry_id];
  // Only trilinear and area lookups read the cone angle (environment_map.h), so only they need curvature.
  const bool need_curvature = reads_footprint(m_options.filter);
  const SurfacePoint sp =
      surface_point(object, ray, hit, true, uses_surface_mapping(object.material), need_curvature);
  out.depth = hit.t;
  out.position = sp.position;
  out.normal = sp.normal;
  out.object_id = float(object.id);

  const RayCone cone{m_spread * hit.t, m_spread};  // the primary cone at the hit
  const Interaction in = interact(object.material, sp.frame(), d, cone, GlassTint::EveryInterface);
  out.direction = in.direction;
  if (in.lit) {  // the light (and texture stage) make the colour: emission and lobes play no part
    const Light& light = m_scene.light();
    const Color lit = fixed_function_lighting(in.lit->surface, light, light.position, sp.position, sp.normal, -d);
    const TextureStage& stage = in.lit->texture;
    switch (stage.source) {
      case TextureStage::Source::None:
        out.color = lit;
        break;
      case TextureStage::Source::Environment:
        out.color = texture_stage(stage, lit, Vec4(lookup(sp.position, stage.direction, stage.spread), 1.0f));
        break;
      case TextureStage::Source::Image:
        out.uv = texture_coordinates(object, stage, sp, m_eye_from_world);
        out.color = texture_stage(stage, lit, sample_stage(stage, out.uv));
        break;
    }
    // The environment's diffuse light, after the texture stage (untextured): SH9 irradiance of
    // the map (not of a probe), unoccluded, at the shading normal.
    out.color += sh_diffuse(*in.bsdf, *m_sh, sp.normal);
    return;
  }
  // One interface, no occlusion: every lobe reads the map (or probe) from the hit point.
  out.color = in.emission;
  for (int k = 0; k < in.lobe_count; ++k) {
    const Lobe& lobe = in.lobes[k];
    const bool split = lobe.alpha > 0.0f && m_prefiltered;
    const Vec3 at = m_options.probe && (split || deferred)
                        ? m_options.probe->lookup_direction(sp.position, lobe.direction)
                        : lobe.direction;
    if (split) {  // the split sum reads the prefiltered map: read now, added in turn
      const SplitSum s = split_sum(in, k, d);
      const Color term = s.weight * m_prefiltered->lookup(at, s.alpha);
      if (deferred) {
        deferred->add(slot, term);
      } else {
        out.color += term;
      }
    } else if (deferred) {
      deferred->add_lookup(slot, lobe.weight(), at, lobe.spread, false, 1.0f);
    } else {
      out.color += lobe.weight() * lookup(sp.position, lobe.direction, lobe.spread);
    }
  }
}

}  // namespace envmap
