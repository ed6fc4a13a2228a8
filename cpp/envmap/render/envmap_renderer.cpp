#include "envmap/render/envmap_renderer.h"

#include <algorithm>
#include <cmath>
#include <variant>

#include "envmap/core/transform.h"
#include "envmap/material/optics.h"
#include "envmap/material/lighting.h"
#include "envmap/scene/surface.h"
#include "envmap/material/texturing.h"

namespace envmap {

EnvmapRenderer::EnvmapRenderer(const Scene& scene, const Camera& camera, const RenderOptions& options)
    : m_scene(scene),
      m_camera(camera),
      m_options(options),
      m_accel(scene.embree_scene(false)),
      m_environment(*scene.environment()),
      m_latlong(dynamic_cast<const LatLongMap*>(&m_environment)),
      m_eye_from_world(camera.eye_from_world()),
      m_spread(camera.pixel_spread_angle()) {}

Color EnvmapRenderer::environment(const Vec3& direction, float cone_angle) const {
  // Nearest and Bilinear read level 0 whatever the cone (environment_map.h): the inline path.
  if (m_latlong && m_options.filter != Filter::Trilinear)
    return m_latlong->sample_level0_rgb(direction, m_options.filter);
  return m_environment.sample(direction, m_options.filter, cone_angle);
}

Color EnvmapRenderer::lookup(const Vec3& point, const Vec3& direction, float cone_angle) const {
  if (m_options.probe) return m_options.probe->sample(point, direction, m_options.filter, cone_angle);
  return environment(direction, cone_angle);
}

ShadedSample EnvmapRenderer::shade(const Ray& ray, const std::optional<Hit>& hit) const {
  ShadedSample out;
  const Vec3& d = ray.direction;
  if (!hit) {
    out.color = environment(d, m_spread);
    out.direction = d;
    return out;
  }
  const SceneObject& object = m_scene.objects()[hit->geometry_id];
  const auto* phong_material = std::get_if<Phong>(&object.material);
  const bool object_space = phong_material && phong_material->texture && phong_material->texgen == TexGen::None;
  // Only trilinear lookups read the cone angle (environment_map.h), so only they need curvature.
  const bool need_curvature = m_options.filter == Filter::Trilinear;
  const SurfacePoint sp = surface_point(object, ray, *hit, true, object_space, need_curvature);
  out.depth = hit->t;
  out.position = sp.position;
  out.normal = sp.normal;
  out.object_id = float(object.id);
  const float width = m_spread * hit->t;  // cone width at the hit
  const Vec3 n = sp.normal;

  if (const auto* mirror = std::get_if<Mirror>(&object.material)) {
    out.direction = reflect(d, n);
    out.color = mirror->tint * lookup(sp.position, out.direction, m_spread + 2.0f * sp.curvature * width);
  } else if (const auto* glass = std::get_if<Glass>(&object.material)) {
    // Entering from outside: eta = 1 / ior; a ray that hits a back face is leaving the glass.
    const float n1 = sp.front_face ? 1.0f : glass->ior, n2 = sp.front_face ? glass->ior : 1.0f;
    const float cos_i = std::clamp(-glm::dot(n, d), 0.0f, 1.0f);
    const Vec3 reflected = reflect(d, n);
    const Refraction<float> refracted = refract(d, n, n1 / n2);
    const float f = refracted.tir ? 1.0f : fresnel(cos_i, n1, n2);
    out.color = f * lookup(sp.position, reflected, m_spread + 2.0f * sp.curvature * width);
    if (!refracted.tir) {
      const float spread = m_spread + std::abs(1.0f - n1 / n2) * sp.curvature * width;
      out.color += (1.0f - f) * glass->tint * lookup(sp.position, refracted.direction, spread);
    }
    out.direction = refracted.tir ? reflected : refracted.direction;
  } else if (const auto* phong = std::get_if<Phong>(&object.material)) {
    const Color lit = fixed_function_lighting({phong->color, phong->specular, phong->shininess}, m_scene.light(),
                                              m_scene.light().position, sp.position, n, -d);
    out.color = lit;
    if (phong->texgen == TexGen::Reflection) {
      out.direction = reflect(d, n);
      const Color env = lookup(sp.position, out.direction, m_spread + 2.0f * sp.curvature * width);
      out.color = apply_tex_env(phong->texenv, lit, Vec4(env, 1.0f), phong->blend_color);
    } else if (phong->texture) {
      const bool sphere = phong->texgen == TexGen::Sphere;
      if (sphere) {
        const Mat3 rotation(m_eye_from_world);
        out.uv = sphere_map_texgen(transform_point(m_eye_from_world, sp.position), rotation * n);
      } else {
        out.uv = surface_uv(object, phong->mapping, sp.object_position, sp.object_normal, sp.mesh_uv);
      }
      const Vec4 texture = sample_texture(*phong->texture, out.uv, !sphere);
      out.color = apply_tex_env(phong->texenv, lit, texture, phong->blend_color);
    }
  } else if (const auto* diffuse = std::get_if<Diffuse>(&object.material)) {
    out.color = fixed_function_lighting({diffuse->color, Color(0.0f), 0.0f}, m_scene.light(), m_scene.light().position,
                                        sp.position, n, -d);
  } else if (const auto* emissive = std::get_if<Emissive>(&object.material)) {
    out.color = emissive->color;
  }
  return out;
}

}  // namespace envmap
