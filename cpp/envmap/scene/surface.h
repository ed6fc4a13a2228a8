#pragma once
/// Internal: the local geometry of a ray hit, shared by the renderers.

#include "envmap/core/types.h"
#include "envmap/geometry/hit.h"
#include "envmap/geometry/ray.h"
#include "envmap/material/material.h"
#include "envmap/material/shading.h"
#include "envmap/scene/scene.h"

namespace envmap {

struct SurfacePoint {
  Vec3 position{0.0f};         ///< world space
  Vec3 normal{0.0f};           ///< unit shading normal, turned to face against the ray
  bool front_face = true;      ///< the ray arrived from the outside (against the geometric normal)
  float curvature = 0.0f;      ///< estimated |dn/ds| (1 / radius for spheres; per triangle for meshes)
  Vec3 object_position{0.0f};  ///< object space
  Vec3 object_normal{0.0f};    ///< object space, unit, outward (not turned)
  Vec2 mesh_uv{0.0f};          ///< interpolated mesh uvs (the uv-sphere parametrisation for spheres)

  /// What the shading core (material/shading.h) needs of the point.
  ShadingFrame frame() const { return {normal, front_face, curvature}; }
};

/// The hit's surface point. Spheres (when `exact_sphere`) use the exact normal at the hit point;
/// triangles interpolate the vertex normals and positions with the hit's barycentrics
/// (point = (1-u-v) p0 + u p1 + v p2). object_position, object_normal and mesh_uv are filled
/// only when `object_space` (surface texture mappings need them; nothing else does);
/// curvature only when `curvature` (ray cones need it; it is left 0 otherwise).
SurfacePoint surface_point(const SceneObject& object, const Ray& ray, const Hit& hit, bool exact_sphere,
                           bool object_space = true, bool curvature = true);

/// Texture coordinates of a surface mapping at an object-space point and normal (material.h).
/// `mesh_uv` is used for SurfaceMapping::UV.
Vec2 surface_uv(const SceneObject& object, SurfaceMapping mapping, const Vec3& object_position,
                const Vec3& object_normal, const Vec2& mesh_uv);

/// Where a Phong texture stage of Source::Image reads its image at `sp` (the envmap and raytrace
/// modes, per pixel): for a sphere map, sphere_map_texgen() of the eye-space point and normal
/// (eye space = `eye_from_world`, a rigid view transform); otherwise surface_uv() of the stage's
/// mapping (needs `sp`'s object-space fields).
Vec2 texture_coordinates(const SceneObject& object, const TextureStage& stage, const SurfacePoint& sp,
                         const Mat4& eye_from_world);

}  // namespace envmap
