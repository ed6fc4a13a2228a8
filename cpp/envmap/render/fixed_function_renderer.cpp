#include "envmap/render/fixed_function_renderer.h"

#include <algorithm>
#include <cmath>
#include <variant>

#include "envmap/core/transform.h"
#include "envmap/material/optics.h"
#include "envmap/material/lighting.h"
#include "envmap/scene/surface.h"
#include "envmap/material/texturing.h"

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
      m_spread(camera.pixel_spread_angle()) {}

ShadedSample FixedFunctionRenderer::shade(const Ray& ray, const std::optional<Hit>& hit) const {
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
  auto reflection_world = [&](Vec3 r[3]) {
    for (int k = 0; k < 3; ++k)
      r[k] = m_world_from_eye_rotation * reflect(vertex[k].to_point, vertex[k].eye_normal);
  };
  auto lighting = [&](const LitSurface& surface) {
    Color lit[3];
    for (int k = 0; k < 3; ++k) {
      lit[k] = clamp01(fixed_function_lighting(surface, m_scene.light(), m_light_eye, vertex[k].eye_position,
                                               vertex[k].eye_normal, Vec3(0.0f, 0.0f, 1.0f)));
    }
    return interpolate(lit, w);
  };

  if (const auto* mirror = std::get_if<Mirror>(&object.material)) {
    Vec3 r[3];
    reflection_world(r);
    out.direction = lookup_direction(interpolate(r, w), reflect(d, sp.normal));
    out.color = mirror->tint * m_environment.sample(out.direction, m_options.filter, m_spread);
  } else if (const auto* glass = std::get_if<Glass>(&object.material)) {
    Vec3 r[3], t[3];
    float f[3];
    reflection_world(r);
    for (int k = 0; k < 3; ++k) {
      const Vec3& n = vertex[k].eye_normal;
      const Vec3& u = vertex[k].to_point;
      const float cos_i = std::clamp(-glm::dot(n, u), 0.0f, 1.0f);
      const Refraction<float> refracted = refract(u, n, 1.0f / glass->ior);
      t[k] = m_world_from_eye_rotation * refracted.direction;
      f[k] = refracted.tir ? 1.0f : fresnel(cos_i, 1.0f, glass->ior);
    }
    const float fr = interpolate(f, w);
    const Vec3 reflected = lookup_direction(interpolate(r, w), reflect(d, sp.normal));
    out.direction = lookup_direction(interpolate(t, w), reflected);
    out.color = fr * m_environment.sample(reflected, m_options.filter, m_spread) +
                (1.0f - fr) * glass->tint * m_environment.sample(out.direction, m_options.filter, m_spread);
  } else if (const auto* phong = std::get_if<Phong>(&object.material)) {
    const Color lit = lighting({phong->color, phong->specular, phong->shininess});
    out.color = lit;
    if (phong->texgen == TexGen::Reflection) {
      Vec3 r[3];
      reflection_world(r);
      out.direction = lookup_direction(interpolate(r, w), reflect(d, sp.normal));
      const Color env = m_environment.sample(out.direction, m_options.filter, m_spread);
      out.color = apply_tex_env(phong->texenv, lit, Vec4(env, 1.0f), phong->blend_color);
    } else if (phong->texture) {
      const bool sphere = phong->texgen == TexGen::Sphere;
      Vec2 st[3];
      for (int k = 0; k < 3; ++k) {
        if (sphere) {
          st[k] = sphere_map_texgen(vertex[k].eye_position, vertex[k].eye_normal);
        } else {
          const Vec3 p = transform_point(object.object_from_world, mesh.positions[tri[k]]);
          const Vec3 n = glm::transpose(Mat3(object.world_from_object)) * mesh.normals[tri[k]];
          st[k] = surface_uv(object, phong->mapping, p, n, mesh.uvs.empty() ? Vec2(0.0f) : mesh.uvs[tri[k]]);
        }
      }
      out.uv = interpolate(st, w);
      const Vec4 texture = sample_texture(*phong->texture, out.uv, !sphere);
      out.color = apply_tex_env(phong->texenv, lit, texture, phong->blend_color);
    }
  } else if (const auto* diffuse = std::get_if<Diffuse>(&object.material)) {
    out.color = lighting({diffuse->color, Color(0.0f), 0.0f});
  } else if (const auto* emissive = std::get_if<Emissive>(&object.material)) {
    out.color = emissive->color;
  }
  return out;
}

}  // namespace envmap
