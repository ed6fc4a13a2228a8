#include "envmap/accel/sphere_batch.h"

#include <algorithm>
#include <cstddef>
#include <cstdint>

#include "envmap/accel/sphere_intersect.h"
#include "envmap/core/simd_path.h"

namespace envmap {
namespace {

// Loops of inlined arithmetic and selects over the rays: GCC vectorises them (-fopt-info-vec),
// 4 wide for the baseline and 8 wide for AVX2.

// One sphere against every ray, narrowing t; (cx, cy, cz) keep the centre of each ray's nearest.
__attribute__((always_inline)) inline void sphere_loop(float center_x, float center_y, float center_z, float radius,
                                                       std::uint32_t sphere_id,
                                                       const float* __restrict ox, const float* __restrict oy,
                                                       const float* __restrict oz, const float* __restrict dx,
                                                       const float* __restrict dy, const float* __restrict dz,
                                                       const float* __restrict t_min, std::size_t count,
                                                       float* __restrict t, std::uint32_t* __restrict id,
                                                       std::uint32_t* __restrict found, float* __restrict cx,
                                                       float* __restrict cy, float* __restrict cz) {
  for (std::size_t k = 0; k < count; ++k) {
    const Vec3 center(center_x, center_y, center_z);  // built here: a Vec3 parameter stayed in memory
    float hit_t = 0.0f;
    const bool hit = intersect_sphere(center, radius, Vec3(ox[k], oy[k], oz[k]), Vec3(dx[k], dy[k], dz[k]), t_min[k],
                                      t[k], hit_t);
    t[k] = hit ? hit_t : t[k];
    id[k] = hit ? sphere_id : id[k];
    found[k] = hit ? 1u : found[k];
    cx[k] = hit ? center.x : cx[k];
    cy[k] = hit ? center.y : cy[k];
    cz[k] = hit ? center.z : cz[k];
  }
}

// The normal at each ray's hit, in place of its sphere's centre.
__attribute__((always_inline)) inline void normal_loop(const float* __restrict ox, const float* __restrict oy,
                                                       const float* __restrict oz, const float* __restrict dx,
                                                       const float* __restrict dy, const float* __restrict dz,
                                                       const float* __restrict t, std::size_t count,
                                                       float* __restrict cx, float* __restrict cy,
                                                       float* __restrict cz) {
  for (std::size_t k = 0; k < count; ++k) {
    const Vec3 n = sphere_normal(Vec3(cx[k], cy[k], cz[k]), Vec3(ox[k], oy[k], oz[k]), Vec3(dx[k], dy[k], dz[k]), t[k]);
    cx[k] = n.x;
    cy[k] = n.y;
    cz[k] = n.z;
  }
}

// Each loop runs in a function of its own, for each path, whose __restrict pointer parameters
// tell GCC the arrays do not overlap (inlined into a caller, the loop's own qualifiers were
// dropped, and the alias checks it would need instead are too many for it to vectorise).
#define ENVMAP_SPHERE_KERNELS(suffix, target)                                                                  \
  target void sphere_##suffix(float center_x, float center_y, float center_z, float radius,                   \
                              std::uint32_t sphere_id, const float* __restrict ox, const float* __restrict oy, \
                              const float* __restrict oz, const float* __restrict dx,                         \
                              const float* __restrict dy, const float* __restrict dz,                         \
                              const float* __restrict t_min, std::size_t count, float* __restrict t,           \
                              std::uint32_t* __restrict id, std::uint32_t* __restrict found,                  \
                              float* __restrict cx, float* __restrict cy, float* __restrict cz) {             \
    sphere_loop(center_x, center_y, center_z, radius, sphere_id, ox, oy, oz, dx, dy, dz, t_min, count, t, id,  \
                found, cx, cy, cz);                                                                            \
  }                                                                                                            \
  target void normals_##suffix(const float* __restrict ox, const float* __restrict oy,                        \
                               const float* __restrict oz, const float* __restrict dx,                        \
                               const float* __restrict dy, const float* __restrict dz,                        \
                               const float* __restrict t, std::size_t count, float* __restrict cx,            \
                               float* __restrict cy, float* __restrict cz) {                                  \
    normal_loop(ox, oy, oz, dx, dy, dz, t, count, cx, cy, cz);                                                 \
  }
ENVMAP_SPHERE_KERNELS(baseline, )
ENVMAP_SPHERE_KERNELS(avx2, ENVMAP_TARGET_AVX2)
#undef ENVMAP_SPHERE_KERNELS

}  // namespace

void nearest_spheres(const DirectSphere* spheres, std::size_t sphere_count, const RayArrays& rays, std::size_t count,
                     const SphereHits& out, SimdPath path) {
  std::fill(out.found, out.found + count, 0u);
  if (sphere_count == 0) return;  // a scene of meshes only: nothing to find, no normals to make
  std::fill(out.id, out.id + count, 0u);
  for (float* centre : {out.nx, out.ny, out.nz}) std::fill(centre, centre + count, 0.0f);
  const bool avx2 = runs_avx2(path);
  for (std::size_t s = 0; s < sphere_count; ++s) {
    const DirectSphere& sphere = spheres[s];
    (avx2 ? sphere_avx2 : sphere_baseline)(sphere.center.x, sphere.center.y, sphere.center.z, sphere.radius,
                                           sphere.id, rays.ox, rays.oy, rays.oz, rays.dx, rays.dy, rays.dz,
                                           rays.t_min, count, out.t, out.id, out.found, out.nx, out.ny, out.nz);
  }
  (avx2 ? normals_avx2 : normals_baseline)(rays.ox, rays.oy, rays.oz, rays.dx, rays.dy, rays.dz, out.t, count,
                                           out.nx, out.ny, out.nz);
}

}  // namespace envmap
