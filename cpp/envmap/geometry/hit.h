#pragma once
/// What a ray hit: returned by EmbreeScene::intersect as std::optional<Hit> (a miss is nullopt).

#include <cstdint>

#include "envmap/core/types.h"

namespace envmap {

struct Hit {
  float t = 0.0f;                ///< ray parameter of the hit
  std::uint32_t geometry_id = 0; ///< id returned by EmbreeScene::add_*
  std::uint32_t primitive_id = 0;///< triangle index within the mesh (0 for a sphere)
  Vec2 barycentric{0.0f};        ///< Embree's (u, v): point = (1-u-v) p0 + u p1 + v p2 (triangles)
  Vec3 geometric_normal{0.0f};   ///< unit, world space, on the side of the winding (p1-p0)x(p2-p0) / outward for spheres
};

}  // namespace envmap
