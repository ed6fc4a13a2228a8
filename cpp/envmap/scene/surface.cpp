#include "envmap/scene/surface.h"

#include <algorithm>
#include <cmath>

#include "envmap/core/transform.h"
#include "envmap/material/texture_mapping.h"
#include "envmap/material/texturing.h"

namespace envmap {
namespace {

// Largest change of the unit normal per unit length along the triangle's edges: a cheap
// estimate of the curvature the ray-cone spread grows with (zero for flat shading).
float triangle_curvature(const Vec3 p[3], const Vec3 n[3]) {
  float curvature = 0.0f;
  for (int a = 0; a < 3; ++a) {
    const int b = (a + 1) % 3;
    const float length = glm::length(p[b] - p[a]);
    if (length > 0.0f) curvature = std::max(curvature, glm::length(n[b] - n[a]) / length);
  }
  return curvature;
}

Vec2 sphere_uv(const Vec3& q) {  // geometry/shapes.h make_uv_sphere: uv = (phi / 2 pi, 1 - theta / pi)
  float phi = std::atan2(q.x, q.z);
  if (phi < 0.0f) phi += 2.0f * kPi;
  const float theta = std::acos(std::clamp(q.y, -1.0f, 1.0f));
  return {phi / (2.0f * kPi), 1.0f - theta / kPi};
}

}  // namespace

SurfacePoint surface_point(const SceneObject& object, const Ray& ray, const Hit& hit, bool exact_sphere,
                           bool object_space, bool curvature) {
  SurfacePoint sp;
  Vec3 outward;
  if (object.is_sphere && exact_sphere) {
    sp.position = ray.origin + hit.t * ray.direction;
    outward = glm::normalize(sp.position - object.center);
    sp.curvature = 1.0f / object.radius;
    if (object_space) {
      sp.object_position = transform_point(object.object_from_world, sp.position);
      const auto& sphere = std::get<SphereSource>(object.source);
      sp.mesh_uv = sphere_uv(glm::normalize(sp.object_position - sphere.center));
    }
    sp.front_face = glm::dot(outward, ray.direction) < 0.0f;
  } else {
    const Mesh& mesh = object.mesh;
    const IVec3 tri = mesh.triangles[hit.primitive_id];
    const float u = hit.barycentric.x, v = hit.barycentric.y, w = 1.0f - u - v;
    const Vec3 p[3] = {mesh.positions[tri.x], mesh.positions[tri.y], mesh.positions[tri.z]};
    const Vec3 n[3] = {mesh.normals[tri.x], mesh.normals[tri.y], mesh.normals[tri.z]};
    sp.position = w * p[0] + u * p[1] + v * p[2];
    outward = w * n[0] + u * n[1] + v * n[2];
    const float length = glm::length(outward);
    outward = length > 0.0f ? outward / length : hit.geometric_normal;
    if (curvature) sp.curvature = triangle_curvature(p, n);  // six square roots: only when asked
    if (object_space) {
      if (!mesh.uvs.empty()) sp.mesh_uv = w * mesh.uvs[tri.x] + u * mesh.uvs[tri.y] + v * mesh.uvs[tri.z];
      sp.object_position = transform_point(object.object_from_world, sp.position);
    }
    // The winding decides inside and outside; the interpolated normal may differ near silhouettes.
    sp.front_face = glm::dot(hit.geometric_normal, ray.direction) < 0.0f;
  }
  // Normals go to object space by the transpose of world_from_object (the inverse of the normal matrix).
  if (object_space)
    sp.object_normal = glm::normalize(glm::transpose(Mat3(object.world_from_object)) * outward);
  sp.normal = sp.front_face ? outward : -outward;
  return sp;
}

Vec2 surface_uv(const SceneObject& object, SurfaceMapping mapping, const Vec3& object_position,
                const Vec3& object_normal, const Vec2& mesh_uv) {
  switch (mapping) {
    case SurfaceMapping::UV:
      return mesh_uv;
    case SurfaceMapping::Cylindrical: {
      CylindricalMapping m;
      m.z_min = object.object_lower.z;
      m.height = std::max(object.object_upper.z - object.object_lower.z, 1e-20f);
      return cylindrical_uv(object_position, m);
    }
    case SurfaceMapping::Spherical:
      return spherical_uv(object_position);
    case SurfaceMapping::Cubic:
      return cubic_uv(object_position, object_normal, CubicMapping{object.object_lower, object.object_upper});
  }
  return mesh_uv;
}

Vec2 texture_coordinates(const SceneObject& object, const TextureStage& stage, const SurfacePoint& sp,
                         const Mat4& eye_from_world) {
  if (stage.sphere_map)
    return sphere_map_texgen(transform_point(eye_from_world, sp.position), Mat3(eye_from_world) * sp.normal);
  return surface_uv(object, stage.mapping, sp.object_position, sp.object_normal, sp.mesh_uv);
}

}  // namespace envmap
