#include "envmap/render/fixed_function_renderer.h"

#include "envmap/core/transform.h"
#include "envmap/environment/sh_irradiance.h"
#include "envmap/material/lighting.h"
#include "envmap/material/optics.h"
#include "envmap/material/shading.h"
#include "envmap/material/texturing.h"
#include "envmap/scene/surface.h"

namespace envmap {
namespace {

// The eye-space quantities OpenGL knows at one vertex.
struct Vertex {
  Vec3 eye_position;
  Vec3 eye_normal;
  Vec3 to_point;  // unit, eye -> vertex (the sphere map's and reflection map's u)
};

template <typename T>
T interpolate(const T v[3], const Vec3& w) {
  return w.x * v[0] + w.y * v[1] + w.z * v[2];
}

Color clamp01(const Color& c) { return glm::clamp(c, Color(0.0f), Color(1.0f)); }

// A direction that is safe to look up: the interpolation of opposed vectors may vanish.
Vec3 lookup_direction(const Vec3& d, const Vec3& fallback) { return glm::dot(d, d) > 1e-12f ? d : fallback; }

}  // namespace

FixedFunctionRenderer::FixedFunctionRenderer(const Scene& scene, const Camera& camera,
                                             const RenderOptions& options)
    : m_scene(scene),
      m_options(options),
      m_accel(scene.embree_scene(true)),
      m_environment(*scene.environment()),
      m_eye_from_world(camera.eye_from_world()),
      m_world_from_eye_rotation(glm::transpose(Mat3(m_eye_from_world))),
      m_light_eye(transform_point(m_eye_from_world, scene.light().position)),
      m_spread(camera.pixel_spread_angle()) {
  for (const SceneObject& object : scene.objects()) {
    if (is_lit(object.material)) m_sh = sh_projection(scene.environment());
  }
}

// Deterministic: the sample key (for the ray tracer's random choices) is not needed.
ShadedSample FixedFunctionRenderer::shade(const Ray& ray, const std::optional<Hit>& hit, const SampleKey&) const {
  ShadedSample out;
  const Vec3& d = ray.direction;
  if (!hit) {
    out.color = m_environment.sample(d, m_options.filter, m_spread);
    out.direction = d;
    return out;
  }
  const SceneObject& object = m_scene.objects()[hit->geometry_id];
  const SurfacePoint sp = surface_point(object, ray, *hit, false, false);  // per-vertex data is read below
  out.depth = hit->t;
  out.position = sp.position;
  out.normal = sp.normal;
  out.object_id = float(object.id);

  const Mesh& mesh = object.mesh;
  const IVec3 tri = mesh.triangles[hit->primitive_id];
  const Vec3 w(1.0f - hit->barycentric.x - hit->barycentric.y, hit->barycentric.x, hit->barycentric.y);
  const Mat3 rotation(m_eye_from_world);
  Vertex vertex[3];
  for (int k = 0; k < 3; ++k) {
    vertex[k].eye_position = transform_point(m_eye_from_world, mesh.positions[tri[k]]);
    vertex[k].eye_normal = rotation * mesh.normals[tri[k]];
    vertex[k].to_point = glm::normalize(vertex[k].eye_position);
  }
  // The shading core per vertex, in eye space: one-sided (no flip), entering (eta = 1 / ior),
  // no curvature (the fixed-function pipeline knows none) and so no cone growth.
  Interaction in[3];
  for (int k = 0; k < 3; ++k)
    in[k] = interact(object.material, ShadingFrame{vertex[k].eye_normal, true, 0.0f}, vertex[k].to_point, RayCone{});
  const Interaction& first = in[0];  // what does not vary over the triangle
  // The interpolated world-space direction of lobe `lobe` (zero at a vertex that lacks it).
  auto lobe_direction = [&](int lobe) {
    Vec3 v[3];
    for (int k = 0; k < 3; ++k)
      v[k] = lobe < in[k].lobe_count ? m_world_from_eye_rotation * in[k].lobes[lobe].direction : Vec3(0.0f);
    return interpolate(v, w);
  };
  auto sample = [&](const Vec3& direction) { return m_environment.sample(direction, m_options.filter, m_spread); };
  const Vec3 mirrored = reflect(d, sp.normal);  // where interpolated directions cancel out

  if (first.lobe_count > 0) {  // Mirror, Glass: lobes[0] reflects; Glass's lobes[1] transmits
    const Vec3 reflected = lookup_direction(lobe_direction(0), mirrored);
    const bool transmits = first.lobe_count == 2 || first.tir;  // glass (TIR may vary per vertex)
    if (!transmits) {  // a mirror: its tinted reflection
      out.direction = reflected;
      out.color = first.lobes[0].weight() * sample(out.direction);
    } else {  // glass: Fresnel interpolated per vertex, F env(r) + (1 - F) tint env(t)
      float f[3];
      for (int k = 0; k < 3; ++k) f[k] = in[k].lobes[0].fresnel;
      const float fr = interpolate(f, w);
      out.direction = lookup_direction(lobe_direction(1), reflected);
      out.color = fr * sample(reflected) + (1.0f - fr) * first.transmission_tint * sample(out.direction);
    }
    return out;
  }
  if (!first.lit) {
    out.color = first.emission;
    return out;
  }
  Color lit[3];
  for (int k = 0; k < 3; ++k) {
    lit[k] = clamp01(fixed_function_lighting(first.lit->surface, m_scene.light(), m_light_eye, vertex[k].eye_position,
                                             vertex[k].eye_normal, Vec3(0.0f, 0.0f, 1.0f)));
  }
  // The environment's diffuse light per vertex (SH9 irradiance at the world normal), added
  // after the texture stage and unclamped (an irradiance vertex attribute, not GL lighting).
  Color env[3];
  for (int k = 0; k < 3; ++k) env[k] = sh_diffuse(*first.bsdf, *m_sh, glm::normalize(m_world_from_eye_rotation * vertex[k].eye_normal));
  const Color env_color = interpolate(env, w);
  const Color lit_color = interpolate(lit, w);
  const TextureStage& stage = first.lit->texture;
  out.color = lit_color;
  if (stage.source == TextureStage::Source::Environment) {
    Vec3 r[3];
    for (int k = 0; k < 3; ++k) r[k] = m_world_from_eye_rotation * in[k].lit->texture.direction;
    out.direction = lookup_direction(interpolate(r, w), mirrored);
    out.color = texture_stage(stage, lit_color, Vec4(sample(out.direction), 1.0f));
  } else if (stage.source == TextureStage::Source::Image) {
    Vec2 st[3];
    for (int k = 0; k < 3; ++k) {
      if (stage.sphere_map) {
        st[k] = sphere_map_texgen(vertex[k].eye_position, vertex[k].eye_normal);
      } else {
        const Vec3 p = transform_point(object.object_from_world, mesh.positions[tri[k]]);
        const Vec3 n = glm::transpose(Mat3(object.world_from_object)) * mesh.normals[tri[k]];
        st[k] = surface_uv(object, stage.mapping, p, n, mesh.uvs.empty() ? Vec2(0.0f) : mesh.uvs[tri[k]]);
      }
    }
    out.uv = interpolate(st, w);
    out.color = texture_stage(stage, lit_color, sample_stage(stage, out.uv));
  }
  out.color += env_color;
  return out;
}

}  // namespace envmap
