#pragma once
/// The closed-form sphere test of sphere_intersect.h over many rays at once (structure of
/// arrays), vectorised for AVX2 where the CPU has it (core/simd_path.h): EmbreeScene's direct
/// spheres, intersected for a batch of rays as intersect() intersects one. Every lane runs
/// intersect_sphere() and sphere_normal() operation for operation, and the spheres are taken in
/// the same order, each narrowing the ray's range, so each ray gets the bits of intersect()
/// (tests/cpp/accel/sphere_batch_test.cpp).

#include <cstddef>
#include <cstdint>

#include "envmap/core/simd_path.h"
#include "envmap/core/types.h"

namespace envmap {

/// A sphere EmbreeScene intersects itself, with its geometry id.
struct DirectSphere {
  Vec3 center;
  float radius;
  std::uint32_t id;
};

/// Rays k < count: origin (ox, oy, oz)[k], direction (dx, dy, dz)[k], t_min[k].
struct RayArrays {
  const float* ox;
  const float* oy;
  const float* oz;
  const float* dx;
  const float* dy;
  const float* dz;
  const float* t_min;
};

/// What nearest_spheres() found for each ray: t[k] on entry is the ray's t_max, on return the
/// nearest hit's t if found[k] (else unchanged); id[k] that sphere's id, (nx, ny, nz)[k] its
/// outward unit normal there (both unspecified where found[k] is 0).
struct SphereHits {
  float* t;
  std::uint32_t* id;
  std::uint32_t* found;
  float* nx;
  float* ny;
  float* nz;
};

/// The nearest of `spheres` along each of `count` rays. No output may alias an input.
void nearest_spheres(const DirectSphere* spheres, std::size_t sphere_count, const RayArrays& rays, std::size_t count,
                     const SphereHits& out, SimdPath path = best_simd_path());

}  // namespace envmap
